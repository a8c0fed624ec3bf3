// The bytes of one episode's state (swarm::Data), for pickling a _core.Data (cpp/bindings/pickle.cc).
#pragma once

#include <string>

#include "swarm/data.h"
#include "swarm/model.h"

namespace swarm::bindings {

// Everything a step reads that an earlier step or reset wrote: the state arrays, plugin states, RNG
// streams, statistics, events, the spatial index and sweep order kept between steps, observations,
// actions and the packed policy parameters. Not the scratch the stages overwrite before reading, nor
// the plugin pointers (the gains rebuild those).
std::string save_state(const Data& data);

// Writes bytes from save_state into `data`, made by make_data for the same Model (in place, so the
// buffers keep the capacity make_data reserved); throws std::invalid_argument when they were saved for
// another mission or by another engine version, leaving `data` partly written: load into a fresh Data.
void load_state(const Model& model, Data& data, const std::string& bytes);

}  // namespace swarm::bindings
