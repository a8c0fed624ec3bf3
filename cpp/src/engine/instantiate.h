// Building a plugin from its configuration: compile() for the Model, set_tuned_params() for one episode.
#pragma once

#include <memory>
#include <stdexcept>

#include "swarm/config.h"
#include "swarm/registry.h"

namespace swarm {

// The plugin reports the interface it implements, so the downcast is checked without RTTI.
template <typename Kind>
std::unique_ptr<const Kind> instantiate(PluginKind kind, const PluginConfig& config) {
  const PluginInfo& info = find_plugin(kind, config.name);
  std::unique_ptr<Plugin> plugin = info.make(Params(config.name, info.params, config.params));
  if (plugin->kind() != kind) throw std::logic_error("plugin '" + config.name + "' is registered under the wrong kind");
  return std::unique_ptr<const Kind>(static_cast<Kind*>(plugin.release()));
}

}  // namespace swarm
