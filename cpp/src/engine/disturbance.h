// Disturbances for motion models (docs/models.md; the paper: "wind and control noise, additive Gaussian"):
//  - wind: a mean vector plus a gust. With gust_tau = 0 the gust is one Gaussian draw per episode (the
//    by default a wind vector per episode); with gust_tau > 0 it is a first-order Gauss-Markov
//    process g' = -g / tau + sigma sqrt(2 / tau) w, advanced once per step with its exact discretization
//    g <- a g + sigma sqrt(1 - a^2) n, a = exp(-dt / tau), so its stationary spread is sigma.
//  - actuator noise: Gaussian, sigma = actuator_noise * (max - min) of each actuator, added to the
//    command the vehicle applies over one step (the command column itself is left as written); applied
//    to packs of agents by actuate_pack (plugins/motion/lane_noise.h).
// Every draw comes from the agent's own stream data.agent_rng[row]. A disturbance whose size is zero
// draws nothing and adds nothing, so with all of them at zero an episode is bit-identical to a model
// without them.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "swarm/data.h"
#include "swarm/params.h"

namespace swarm {

// `actuator_noise` is the model's default noise level (docs/models.md: the quadrotor's is lower).
inline void add_disturbance_params(ParamTable& table, double actuator_noise = 0.02) {
  table.push_back(float_param("wind_x", 0.0, "m/s", -100.0, 100.0, "mean wind, east component (ENU)"));
  table.push_back(float_param("wind_y", 0.0, "m/s", -100.0, 100.0, "mean wind, north component (ENU)"));
  table.push_back(float_param("wind_z", 0.0, "m/s", -100.0, 100.0, "mean wind, up component (ENU)"));
  table.push_back(float_param("gust_std", 1.0, "m/s", 0.0, 100.0,
                              "gust standard deviation per axis; 0 turns gusts off (no draws)"));
  table.push_back(float_param("gust_tau", 0.0, "s", 0.0, 1e6,
                              "gust correlation time; 0 = one gust per episode, >0 = Gauss-Markov"));
  table.push_back(float_param("actuator_noise", actuator_noise, "", 0.0, 10.0,
                              "actuator noise sigma as a fraction of each actuator's range; 0 = off"));
}

struct Disturbance {
  Eigen::Vector3d mean_ned = Eigen::Vector3d::Zero();  // the models integrate in NED
  double gust_std = 0.0;
  double gust_tau = 0.0;
  double actuator_noise = 0.0;

  explicit Disturbance(const Params& p)
      : mean_ned(p.get("wind_y"), p.get("wind_x"), -p.get("wind_z")),
        gust_std(p.get("gust_std")),
        gust_tau(p.get("gust_tau")),
        actuator_noise(p.get("actuator_noise")) {}

  // The episode's initial wind (NED), drawn at reset.
  void reset_wind(Rng& rng, double* wind_ned) const {
    for (int k = 0; k < 3; ++k) wind_ned[k] = mean_ned[k];
    if (gust_std <= 0.0) return;
    for (int k = 0; k < 3; ++k) wind_ned[k] += gust_std * rng.normal();
  }

  // Advances a Gauss-Markov gust by one step of dt; a constant per-episode gust is left alone.
  void step_wind(Rng& rng, double* wind_ned, double dt) const {
    if (gust_std <= 0.0 || gust_tau <= 0.0) return;
    const double a = std::exp(-dt / gust_tau);
    const double b = gust_std * std::sqrt(1.0 - a * a);
    for (int k = 0; k < 3; ++k) wind_ned[k] = mean_ned[k] + a * (wind_ned[k] - mean_ned[k]) + b * rng.normal();
  }
};

}  // namespace swarm
