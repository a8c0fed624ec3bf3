// Conversions between the Python mission layer's plain values and the engine's structs.
#pragma once

#include <pybind11/pybind11.h>

#include "swarm/config.h"
#include "swarm/engine.h"

namespace swarm::bindings {

// MissionSpec.engine_config() -> MissionConfig, by the field tables of swarm/config.h (mission.cc).
MissionConfig to_config(const pybind11::dict& config);
// The tables as the mission schema: {section: [{name, kind, default, required, min, max, doc, choices,
// plugin_kind, in_file, sub}]}, for python/swarm_evolve/mission/schema.py.
pybind11::dict mission_schema();
// A config's tabled values ({run, teams, groups, policies}), as the schema's defaults are written.
pybind11::dict config_as_python(const MissionConfig& config);

// Every plugin's kind, name, doc, parameter table and pairings.
pybind11::list registry_as_python();

// {team name: {statistic: value}} of an episode, and the statistics' names: score, then the counts, then
// the final position's coordinates (position_stat_names, floats as the score is).
constexpr int kCountStatCount = 9, kPositionStatCount = 3, kStatCount = 1 + kCountStatCount + kPositionStatCount;
pybind11::dict stats_as_python(const Model& model, const Data& data);
pybind11::tuple stat_names();
pybind11::tuple position_stat_names();
// {group name: {statistic: value}}: the same statistics per entity group, in group order.
pybind11::dict group_stats_as_python(const Model& model, const Data& data);

// A recorded episode as numpy arrays: t, pos, vel, att, alive and the event tuples.
pybind11::dict replay_as_python(const Model& model, const Recorder& recorder);

// This step's events as (type, time, a, b, team, hit) tuples.
pybind11::list events_as_python(const std::vector<Event>& events);

// The names of the engine's lists, for Python's one source of them (python/swarm_evolve/_core.pyi).
const char* activation_name(Activation activation);
extern const char* const kEventTypeNames[5];
extern const char* const kStageNames[kStageCount];

}  // namespace swarm::bindings
