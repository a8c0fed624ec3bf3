// `neural`: the shared policy network of the paper. The sense stage has written this group's
// observations and the policy stage has run the network over every agent that shares it; this plugin
// only turns each agent's three outputs into commands (docs/observations.md; plugins/autonomy/policy_commands.h).
#include "plugins/autonomy/policy_commands.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

class Neural final : public Autonomy {
 public:
  explicit Neural(const Params& p)
      : commands_(OutputCommands::from(p)), sensor_range_(p.get("sensor_range")), auto_fire_(p.get_bool("auto_fire")) {}

  bool runs_policy() const override { return true; }
  double sensor_range() const override { return sensor_range_; }

  // The held heading and altitude commands.
  int state_size() const override { return 2; }
  void reset(const Model&, Data& d, int row) const override { reset_held_commands(d, row); }

  void decide(const Model& m, Data& d, int begin, int end) const override {
    for (int i = begin; i < end; ++i) {
      if (!d.alive[i]) continue;
      const double o[3] = {d.policy_out(0, i), d.policy_out(1, i), d.policy_out(2, i)};
      commands_.apply(d, i, o);
      d.cmd.fire[i] = auto_fire_ ? 1 : 0;
    }
  }

 private:
  OutputCommands commands_;
  double sensor_range_;
  bool auto_fire_;
};

}  // namespace

PluginInfo neural_info() {
  ParamTable params = output_command_params();
  params.push_back(float_param("sensor_range", 0.0, "m", 0.0, 1e9, "neighbours farther than this are not observed; 0 = unlimited"));
  params.push_back(bool_param("auto_fire", true, "request fire every step; the weapon still decides whether a shot is possible"));
  return {PluginKind::Autonomy,
          "neural",
          "The shared MLP policy on the 102 observations (docs/observations.md); the entity's `policy` "
          "names its network (default: 102-200-200-50-3 tanh, shared by every neural entity without one).",
          params,
          [](const Params& p) { return std::make_unique<Neural>(p); },
          {}};
}

}  // namespace swarm
