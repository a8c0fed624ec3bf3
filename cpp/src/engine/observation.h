// The sense stage and the 102 observations of SPEC §4 (layout: docs/observations.md, obs_version 1).
// Observations are computed only for live agents of groups whose autonomy runs a policy, straight into
// the columns of their policy's observation matrix, so the policy stage can run one matrix product
// per layer over all of them.
#pragma once

#include "swarm/data.h"
#include "swarm/model.h"
#include "swarm/plugin.h"

namespace swarm {

constexpr int kObsVersion = 1;
constexpr int kObsSize = 102;
constexpr int kObsAllies = 5;
constexpr int kObsEnemies = 5;
constexpr int kPolicyOutputs = 3;  // a target point (or heading, altitude, speed) per agent
constexpr double kObsPosScale = 100.0;    // P, m
constexpr double kObsVelScale = 10.0;     // V, m/s
constexpr double kObsBaseScale = 1000.0;  // D, m

// An autonomy that runs a policy network. compile() finds these by type and gives their groups a
// policy; the sense stage then fills observations for their agents before autonomy runs.
class PolicyAutonomy : public Autonomy {
 public:
  virtual double sensor_range() const = 0;  // m; 0 = unlimited
};

// Sizes the spatial index and the per-policy buffers; part of make_data.
void make_sense_buffers(const Model& model, Data& data);

// Rebuilds the spatial index and writes the observation column of every live policy agent; sets
// data.policy_col and each policy's live list. Does nothing when no group runs a policy.
void sense_stage(const Model& model, Data& data);

}  // namespace swarm
