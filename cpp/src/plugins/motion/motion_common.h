// Shared integration helpers for motion models.
#pragma once

#include <Eigen/Core>

namespace swarm {

// One classical Runge-Kutta step of x' = f(x) with the controls held constant over dt.
template <typename State, typename Derivative>
State rk4_step(const State& x, double dt, Derivative&& f) {
  const State k1 = f(x);
  const State k2 = f(x + 0.5 * dt * k1);
  const State k3 = f(x + 0.5 * dt * k2);
  const State k4 = f(x + dt * k3);
  return x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace swarm
