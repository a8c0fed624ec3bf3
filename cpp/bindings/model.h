// The Python handles of the engine's Model, Data and batched rollout (cpp/bindings/model.cc).
#pragma once

#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "swarm/data.h"
#include "swarm/model.h"

namespace swarm::bindings {

// One tuned plugin parameter as Python gives it: (entity, slot, parameter, value), e.g.
// (0, "controller", "heading_kp", 1.4) for entities[0].controller.heading_kp.
using Gain = std::tuple<int, std::string, std::string, double>;

struct ModelHandle {
  std::shared_ptr<const Model> model;
  pybind11::dict config;  // what it was compiled from: a pickled Model is this, compiled again
  explicit ModelHandle(const pybind11::dict& config);
  const Model& get() const;
  int net(const std::string& name) const;
  pybind11::list policies() const;
  pybind11::array_t<float> initial_policy(const std::string& name) const;
  pybind11::array_t<float> policy_forward(const std::string& name, const pybind11::handle& params,
                                          const pybind11::handle& obs) const;
  std::vector<std::string> agent_kind() const;
  std::vector<std::string> team_names() const;
};

struct DataHandle {
  std::shared_ptr<const Model> model;
  pybind11::object model_object;  // the Python Model, so a pickled Data and its Model pickle once
  Data data;
  std::vector<Gain> gains;        // as last set: a pickled Data rebuilds its tuned plugins from them
  explicit DataHandle(const pybind11::object& model);  // a _core.Model
  void set_policy(const std::string& name, const pybind11::handle& params);
  void reset_policies();
  void set_gains(const std::vector<Gain>& gains);
  void reset(uint64_t seed);
  void step_observe();
  void step_advance();
  pybind11::dict score();
  pybind11::dict run(uint64_t seed, bool record, bool profile);
  pybind11::array columns3(pybind11::handle self, int which) const;

 private:
  void check_running() const;
};

class RolloutHandle {
 public:
  explicit RolloutHandle(const ModelHandle& model);
  // gains: empty, or one list per episode.
  pybind11::list run(const std::vector<uint64_t>& seeds, const pybind11::list& members, bool record,
                     const std::vector<std::vector<Gain>>& gains);

 private:
  std::shared_ptr<const Model> model;
  std::vector<std::unique_ptr<Data>> episodes_;
  std::vector<PolicyScratch> scratch_;
};

// {steps, sim_time, teams} of an ended episode.
pybind11::dict summary(const Model& model, const Data& data);

void bind_model(pybind11::module_& m);

}  // namespace swarm::bindings
