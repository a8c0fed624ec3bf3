// `external`: flies each agent from the command buffer data.action, which outside code (Python, between
// step_observe and step_advance) writes. Its agents are observed like `neural` agents, so the outside
// policy sees the same 102 observations (data.obs). The buffer holds either a policy's three outputs,
// mapped exactly as `neural` maps its network's (plugins/autonomy/policy_commands.h), or direct commands.
#include "plugins/autonomy/policy_commands.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

enum Input { kOutputsInput = 0, kCommandsInput = 1 };

class External final : public Autonomy {
 public:
  explicit External(const Params& p)
      : commands_(OutputCommands::from(p)),
        input_(p.get_int("input")),
        sensor_range_(p.get("sensor_range")),
        auto_fire_(p.get_bool("auto_fire")) {}

  bool observes() const override { return true; }
  double sensor_range() const override { return sensor_range_; }

  int state_size() const override { return 2; }
  void reset(const Model&, Data& d, int row) const override {
    reset_held_commands(d, row);
    // A fresh episode starts from "no command": outputs of zero hold the spawn heading and altitude; for
    // direct commands, the spawn heading and altitude at zero speed would stall an aircraft, so the
    // buffer starts at the spawn heading, altitude and speed.
    if (input_ == kOutputsInput) {
      d.action.col(row).setZero();
    } else {
      d.action.col(row) << d.att(2, row), d.pos(2, row), d.vel.col(row).norm();
    }
  }

  void decide(const Model&, Data& d, int begin, int end) const override {
    for (int i = begin; i < end; ++i) {
      if (!d.alive[i]) continue;
      if (input_ == kOutputsInput) {
        const double o[3] = {d.action(0, i), d.action(1, i), d.action(2, i)};
        commands_.apply(d, i, o);
      } else {
        d.cmd.heading[i] = wrap_angle(d.action(0, i));
        d.cmd.altitude[i] = d.action(1, i);
        d.cmd.speed[i] = std::max(0.0, d.action(2, i));
        d.cmd.has_target[i] = 0;
      }
      d.cmd.fire[i] = auto_fire_ ? 1 : 0;
    }
  }

 private:
  OutputCommands commands_;
  int input_;
  double sensor_range_;
  bool auto_fire_;
};

}  // namespace

PluginInfo external_info() {
  ParamTable params = {choice_param("input", {"policy_outputs", "commands"}, kOutputsInput,
                                    "policy_outputs: action = a policy's 3 outputs in [-1, 1], mapped as `neural` "
                                    "maps them; commands: action = (heading rad ENU, altitude m, speed m/s)")};
  for (ParamDef& def : output_command_params()) params.push_back(def);
  params.push_back(float_param("sensor_range", 0.0, "m", 0.0, 1e9, "neighbours farther than this are not observed; 0 = unlimited"));
  params.push_back(bool_param("auto_fire", true, "request fire every step; the weapon still decides whether a shot is possible"));
  return {PluginKind::Autonomy,
          "external",
          "Flies each agent from a command buffer written from Python between step_observe and step_advance "
          "(swarm_evolve.Episode; swarm_evolve.env): a policy's 3 outputs, mapped as `neural` maps them, or direct heading, "
          "altitude and speed commands. Its agents are observed like neural ones.",
          params,
          [](const Params& p) { return std::make_unique<External>(p); },
          {}};
}

}  // namespace swarm
