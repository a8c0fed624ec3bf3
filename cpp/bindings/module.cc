// swarm_evolve._core: the engine's Python face. Conversions live in convert.cc, the Model/Data/Rollout handles
// in model.cc, the vector env's lockstep in lockstep.cc, test hooks in testing.cc (as _core._testing); this
// file only assembles the module.
#include <pybind11/pybind11.h>

#include "convert.h"
#include "engine/mlp.h"
#include "engine/observation.h"
#include "model.h"

namespace py = pybind11;

namespace swarm::bindings {
void bind_testing(py::module_& t);
void bind_lockstep(py::module_& m);

// The instruction set the engine was compiled for, as far as it changes results: whether a * b + c may be
// contracted into one FMA (one rounding instead of two), and Eigen's packet width, which sets the order of
// its reductions. Episodes are bit-identical between builds with the same value (tests/engine/
// test_determinism.py keys its golden score by it). "x86-64" is the baseline a SWARM_PORTABLE build
// targets (SSE2, no FMA).
#if defined(__x86_64__) && defined(__FMA__)
#define SWARM_ISA_FMA "+fma"
#else
#define SWARM_ISA_FMA ""
#endif
#if defined(__AVX512F__)
constexpr const char* kBuildIsa = "avx512f" SWARM_ISA_FMA;
#elif defined(__AVX2__)
constexpr const char* kBuildIsa = "avx2" SWARM_ISA_FMA;
#elif defined(__AVX__)
constexpr const char* kBuildIsa = "avx" SWARM_ISA_FMA;
#elif defined(__x86_64__)
constexpr const char* kBuildIsa = "x86-64" SWARM_ISA_FMA;
#elif defined(__aarch64__)
constexpr const char* kBuildIsa = "aarch64";
#else
constexpr const char* kBuildIsa = "unknown";
#endif

// Whether the engine was built with AddressSanitizer (`make sanitize` checks it is testing what it meant to).
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kBuildSanitized = true;
#else
constexpr bool kBuildSanitized = false;
#endif
}  // namespace swarm::bindings

PYBIND11_MODULE(_core, m) {
  using namespace swarm;
  using namespace swarm::bindings;
  m.doc() = "The swarm engine, compiled (private: use the swarm_evolve package, e.g. swarm_evolve.Simulator)";
  m.def("plugin_registry", &registry_as_python, "Every plugin's kind, name, doc and parameter table.");
  bind_model(m);
  bind_lockstep(m);
  py::module_ testing = m.def_submodule("_testing");
  bind_testing(testing);
  m.attr("OBS_SIZE") = kObsSize;
  m.attr("OBS_VERSION") = kObsVersion;
  py::tuple events(5);
  for (int i = 0; i < 5; ++i) events[i] = kEventTypeNames[i];
  m.attr("EVENT_TYPES") = events;
  py::tuple stages(static_cast<size_t>(kStageCount));
  for (int i = 0; i < kStageCount; ++i) stages[i] = kStageNames[i];
  m.attr("STAGE_NAMES") = stages;
  m.attr("ACTIVATIONS") = py::make_tuple(kActivationNames[0], kActivationNames[1], kActivationNames[2]);
  m.attr("STAT_NAMES") = stat_names();
  m.attr("POSITION_STAT_NAMES") = position_stat_names();
  m.attr("PRECISIONS") = py::make_tuple(kPrecisionNames[0], kPrecisionNames[1], kPrecisionNames[2]);
  m.attr("DEFAULT_POLICY_NAME") = kDefaultPolicyName;
  m.attr("DEFAULT_POLICY_HIDDEN") =
      py::make_tuple(kDefaultPolicyHidden[0], kDefaultPolicyHidden[1], kDefaultPolicyHidden[2]);
  m.attr("MAX_TEAMS") = kMaxTeams;
  m.attr("POSITION_LIMIT") = kPositionLimit;
  m.attr("MISSION_SCHEMA") = mission_schema();
  m.attr("POLICY_OUTPUTS") = kPolicyOutputs;
  m.attr("BUILD_ISA") = kBuildIsa;
  m.attr("BUILD_SANITIZED") = kBuildSanitized;
}
