// _core.Lockstep: the two phases of one step over many episodes in one call, with the GIL released, for the
// env's vector form (swarm_evolve.env.vector). The observe phase runs every network once per layer over
// the live agents of all the episodes, as the batched rollout does (engine/episode.cc), so each episode's
// step is the bits step_observe and step_advance give it alone.
#include <stdexcept>
#include <vector>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "engine/mlp.h"
#include "engine/observation.h"
#include "model.h"
#include "swarm/engine.h"

namespace py = pybind11;

namespace swarm::bindings {
namespace {

class LockstepHandle {
 public:
  explicit LockstepHandle(const ModelHandle& m) : model_(m.model) {}

  // Every episode of `datas`: its sense stage, then every network over all of them (an ended episode is
  // observed too, as DataHandle::step_observe allows: its final observations). They must run the same parameters for each network (episodes made with the same `policies`): the
  // batch shares one product per layer between episodes whose parameters have one weights_id.
  void observe(const py::list& datas) {
    gather(datas, /*running_only=*/false);
    const Model& m = *model_;
    py::gil_scoped_release release;
    for (Data* d : active_) {
      begin_step(m, *d);
      sense_stage(m, *d);
    }
    batched_policy_stage(m, active_.data(), static_cast<int>(active_.size()), scratch_);
  }

  // The rest of the step for the episodes of `datas` that have not ended.
  void advance(const py::list& datas) {
    gather(datas, /*running_only=*/true);
    const Model& m = *model_;
    py::gil_scoped_release release;
    for (Data* d : active_) step_advance(m, *d);
  }

 private:
  void gather(const py::list& datas, bool running_only) {
    active_.clear();
    for (const py::handle& item : datas) {
      DataHandle& h = item.cast<DataHandle&>();
      if (h.model != model_) throw std::invalid_argument("every episode of a lockstep must be of its Model");
      if (!(running_only && h.data.done)) active_.push_back(&h.data);
    }
    const Model& m = *model_;
    scratch_.resize(m.policy_nets.size());
    for (size_t p = 0; p < m.policy_nets.size(); ++p) {
      const int needed = static_cast<int>(active_.size() * m.policy_nets[p].rows.size());
      if (scratch_[p].columns < needed) size_policy_scratch(m.policy_nets[p], needed, scratch_[p]);
    }
  }

  std::shared_ptr<const Model> model_;
  std::vector<Data*> active_;
  std::vector<PolicyScratch> scratch_;
};

}  // namespace

void bind_lockstep(py::module_& m) {
  py::class_<LockstepHandle>(m, "Lockstep", "One step's two phases over many episodes of one Model in one call.")
      .def(py::init<const ModelHandle&>(), py::arg("model"), py::keep_alive<1, 2>())
      .def("observe", &LockstepHandle::observe, py::arg("datas"))
      .def("advance", &LockstepHandle::advance, py::arg("datas"));
}

}  // namespace swarm::bindings
