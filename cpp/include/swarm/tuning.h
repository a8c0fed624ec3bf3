// A member's tunable plugin parameters (issue #11 §4: PID gains, speeds, distances) written into one
// episode. The plugins of the groups they name are rebuilt from the groups' configurations with these
// values, for that Data alone: the Model stays immutable and shared, and episodes with different values
// share it and a lockstep batch. Plugins are built here, once per episode, never inside step().
#pragma once

#include <string>
#include <vector>

#include "swarm/data.h"
#include "swarm/model.h"

namespace swarm {

struct TunedParam {
  int group = 0;                            // the entity group, the mission's entities[group]
  PluginKind slot = PluginKind::Controller;  // Controller, Autonomy, Safety or Weapon
  int index = 0;                            // which plugin of the group's safety chain (0: the first)
  std::string name;                         // a parameter that the plugin's table marks tunable
  double value = 0.0;                       // physical units, within the table's bounds
};

// Replaces the values `data` had: groups and slots not named run the Model's plugins again. Throws
// std::invalid_argument naming entities[group].slot.name (slot: safety[index] past the first) when a value is not a finite, in-bounds value of
// a tunable parameter of that group's plugin, and then leaves `data` as it was.
void set_tuned_params(const Model& model, Data& data, const std::vector<TunedParam>& params);

}  // namespace swarm
