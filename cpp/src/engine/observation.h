// The sense stage and the 102 observations of the paper (layout: docs/observations.md, obs_version 1).
// Observations are computed only for live agents of groups whose autonomy observes (Autonomy::observes),
// into the agent's column of data.obs, where the policy stage reads them and Python sees them.
#pragma once

#include "swarm/data.h"
#include "swarm/model.h"

namespace swarm {

constexpr int kObsVersion = 1;
constexpr int kObsSize = 102;
constexpr int kObsAllies = 5;
constexpr int kObsEnemies = 5;
constexpr int kPolicyOutputs = 3;  // a target point (or heading, altitude, speed) per agent
constexpr double kObsPosScale = 100.0;    // P, m
constexpr double kObsVelScale = 10.0;     // V, m/s
constexpr double kObsBaseScale = 1000.0;  // D, m

// Sizes the spatial index, the observation and output columns and the per-policy buffers; part of
// make_data.
void make_sense_buffers(const Model& model, Data& data);

// Rebuilds the spatial index, writes the observation column (data.obs) and heading frame of every live
// agent of an observing group, and each policy's live list. Does nothing when no group observes.
void sense_stage(const Model& model, Data& data);

}  // namespace swarm
