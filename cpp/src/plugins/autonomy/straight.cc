// `straight`: hold the spawn heading and altitude at a fixed speed. The baseline scripted autonomy and
// the reference for kinematics tests.
#include "swarm/data.h"
#include "swarm/registry.h"

namespace swarm {
namespace {

class Straight final : public Autonomy {
 public:
  explicit Straight(const Params& p) : speed_(p.get("speed")) {}

  int state_size() const override { return 3; }  // heading, altitude and speed at spawn

  void reset(const Model&, Data& d, int row) const override {
    d.autonomy_state(0, row) = d.att(2, row);
    d.autonomy_state(1, row) = d.pos(2, row);
    d.autonomy_state(2, row) = d.vel.col(row).norm();
  }

  void decide(const Model&, Data& d, int begin, int end) const override {
    for (int i = begin; i < end; ++i) {
      d.cmd.heading[i] = d.autonomy_state(0, i);
      d.cmd.altitude[i] = d.autonomy_state(1, i);
      d.cmd.speed[i] = speed_ > 0 ? speed_ : d.autonomy_state(2, i);
      d.cmd.has_target[i] = 0;
      d.cmd.fire[i] = 0;
    }
  }

 private:
  double speed_;
};

}  // namespace

PluginInfo straight_info() {
  return {PluginKind::Autonomy,
          "straight",
          "Hold the spawn heading and altitude.",
          {float_param("speed", 0.0, "m/s", 0.0, 1e3, "commanded speed; 0 keeps the spawn speed")},
          [](const Params& p) { return std::make_unique<Straight>(p); },
          {}};
}

}  // namespace swarm
