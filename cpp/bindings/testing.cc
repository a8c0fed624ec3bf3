// _core._testing: hooks for tests and benchmarks into engine internals (the SIMD lane functions, the
// spatial index, the bare policy forward, the mission config as filled). Not part of the API.
#include <chrono>
#include <limits>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "convert.h"
#include "engine/fast_math.h"
#include "engine/mlp.h"
#include "engine/observation.h"
#include "engine/sensing.h"
#include "model.h"
#include "plugins/motion/lane_math.h"

namespace py = pybind11;

namespace swarm::bindings {
namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

// Applies one of the motion models' lane functions (plugins/motion/lane_math.h) to whole arrays, eight
// values at a time. The last pack is padded with its last value.
py::array_t<double> lane_function(const std::string& name, const DoubleArray& a, const DoubleArray& b) {
  if (name != "atan2" && name != "atan2_loop" && name != "asin" && name != "cos_2pi" && name != "sin_2pi")
    throw std::invalid_argument("unknown lane function '" + name + "' (atan2, atan2_loop, asin, cos_2pi or sin_2pi)");
  if (a.size() != b.size()) throw std::invalid_argument("lane_function: the two arrays differ in size");
  const py::ssize_t n = a.size();
  py::array_t<double> out(n);
  const double *pa = a.data(), *pb = b.data();
  double* po = out.mutable_data();
  for (py::ssize_t begin = 0; begin < n; begin += kLanes) {
    Lane x, y;
    for (int l = 0; l < kLanes; ++l) {
      const py::ssize_t i = std::min<py::ssize_t>(begin + l, n - 1);
      x[l] = pa[i], y[l] = pb[i];
    }
    Lane r, c, s;
    if (name == "atan2") {
      r = lane_atan2(x, y);
    } else if (name == "atan2_loop") {
      r = lane_atan2_loop(x, y);
    } else if (name == "asin") {
      r = lane_asin(x);
    } else {
      lane_sincos_2pi(x, c, s);
      r = name == "cos_2pi" ? c : s;
    }
    for (int l = 0; l < kLanes && begin + l < n; ++l) po[begin + l] = r[l];
  }
  return out;
}

// The k nearest allies and enemies of every point, as agent indices (-1 where fewer exist within range),
// by the cell walk or by the sense stage's packed scan.
py::tuple k_nearest(const DoubleArray& pos, const py::array_t<int, py::array::c_style | py::array::forcecast>& team,
                    int k, double range, bool packed) {
  if (pos.ndim() != 2 || pos.shape(1) != 3) throw std::invalid_argument("pos must have shape (n, 3)");
  const int n = static_cast<int>(pos.shape(0));
  if (team.ndim() != 1 || team.shape(0) != n) throw std::invalid_argument("team must have shape (n,)");
  if (k < 1 || k > kMaxNeighbours) throw std::invalid_argument("k must be in [1, 16]");
  if (packed && k != kObsAllies) throw std::invalid_argument("packed queries take k = " + std::to_string(kObsAllies));
  Eigen::Matrix3Xd p(3, n);
  std::vector<std::vector<int>> team_rows;
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) p(c, i) = pos.at(i, c);
    const int t = team.at(i);
    if (t < 0 || t > 1000) throw std::invalid_argument("team ids must be in [0, 1000]");
    if (t >= static_cast<int>(team_rows.size())) team_rows.resize(t + 1);
    team_rows[t].push_back(i);
  }
  std::vector<TeamGrid> grids;
  init_grids(grids, team_rows);
  build_grids(grids, team_rows, p, std::vector<uint8_t>(n, 1));
  const double range2 = range > 0 ? range * range : std::numeric_limits<double>::infinity();
  py::array_t<int> allies({n, k}), enemies({n, k});
  for (int i = 0; i < n; ++i) {
    Neighbours a, e;
    const Eigen::Vector3d q = p.col(i);
    if (packed) {  // a pack of one observer: the same kernel as the sense stage's packs of eight
      nearest_in_pack<kObsAllies>(grids[team.at(i)], p, &i, 1, range2, &a);
      for (size_t t = 0; t < grids.size(); ++t)
        if (static_cast<int>(t) != team.at(i)) nearest_in_pack<kObsAllies>(grids[t], p, &i, 1, range2, &e);
    } else {
      query_grid(grids[team.at(i)], q, i, range2, k, a);
      for (size_t t = 0; t < grids.size(); ++t)
        if (static_cast<int>(t) != team.at(i)) query_grid(grids[t], q, i, range2, k, e);
    }
    for (int s = 0; s < k; ++s) {
      allies.mutable_at(i, s) = s < a.count ? a.idx[s] : -1;
      enemies.mutable_at(i, s) = s < e.count ? e.idx[s] : -1;
    }
  }
  return py::make_tuple(allies, enemies);
}

// Seconds for `repeats` bare forward passes of the named network over `n` columns: the floor an
// episode's policy stage is measured against (benchmarks/episode.py).
double time_policy_forward(const ModelHandle& handle, const std::string& name, const FloatArray& params, int n,
                           int repeats) {
  const Model& m = handle.get();
  const PolicyNet& net = m.policy_nets[handle.net(name)];
  if (params.ndim() != 1 || params.shape(0) != net.n_params)
    throw std::invalid_argument("policy '" + name + "' takes " + std::to_string(net.n_params) + " parameters");
  if (n < 1 || repeats < 1) throw std::invalid_argument("n and repeats must be positive");
  PolicyBuffers b = standalone_policy(net, params.data(), n);
  Eigen::MatrixXf x = Eigen::MatrixXf::Constant(net.layers.front(), n, 0.1f);
  Eigen::MatrixXf y(panels_for(net.layers.back()) * kPanel, n);
  std::vector<const float*> xs(n);
  std::vector<float*> ys(n);
  py::gil_scoped_release release;
  const auto start = std::chrono::steady_clock::now();
  for (int r = 0; r < repeats; ++r) {
    // The pointers are rebuilt per pass, as the policy stage rebuilds them per step.
    for (int j = 0; j < n; ++j) xs[j] = x.col(j).data(), ys[j] = y.col(j).data();
    mlp_forward(net, b.layers.data(), xs.data(), ys.data(), n, b.scratch);
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

void bind_testing(py::module_& t) {
  t.doc() = "test and benchmark hooks into engine internals (not API)";
  t.def("lane_function", &lane_function, py::arg("name"), py::arg("a"), py::arg("b"),
        "atan2(a, b) (on vectors, or atan2_loop: in a loop over the lanes), asin(a), cos(2 pi a) or "
        "sin(2 pi a) as the engine computes them on SIMD lanes.");
  t.def("k_nearest", &k_nearest, py::arg("pos"), py::arg("team"), py::arg("k") = kObsAllies,
        py::arg("sensor_range") = 0.0, py::arg("packed") = false,
        "Indices of the k nearest allies and enemies of every point; packed: the sense stage's scan.");
  t.def("time_policy_forward", &time_policy_forward, py::arg("model"), py::arg("name"), py::arg("params"),
        py::arg("n"), py::arg("repeats"), "Seconds for `repeats` bare forward passes over `n` columns.");
  t.def("bf16_kernel", [] { return std::string(dense_kernel_name(bf16_kernel_available())); },
        "The kernel a bf16 policy gets on this machine: amx_bf16, avx512_bf16 or fp32 (none).");
  t.def("set_bf16_kernel_cap", [](const std::string& name) {
    if (name == "none") return set_bf16_kernel_cap(-1);
    for (int k = 0; k < 3; ++k)
      if (name == dense_kernel_name(static_cast<DenseKernel>(k))) return set_bf16_kernel_cap(k);
    throw std::invalid_argument("unknown kernel '" + name + "' (amx_bf16, avx512_bf16, fp32 or none)");
  }, py::arg("kernel"), "Caps the bf16 kernel of models compiled afterwards ('none' lifts the cap).");
  t.def("int8_kernels", [] {
    std::vector<std::string> out;
    for (int k = 0; k < kDenseKernelCount; ++k)
      if (is_int8(static_cast<DenseKernel>(k)) && int8_kernel_runs(static_cast<DenseKernel>(k)))
        out.push_back(dense_kernel_name(static_cast<DenseKernel>(k)));
    return out;
  }, "The int8 kernels this CPU runs, the scalar one first; an int8 policy gets the last unless one is forced.");
  t.def("set_int8_kernel", [](const std::string& name) {
    if (name == "auto") return set_int8_kernel(-1);
    for (int k = 0; k < kDenseKernelCount; ++k) {
      const auto kernel = static_cast<DenseKernel>(k);
      if (!is_int8(kernel) || name != dense_kernel_name(kernel)) continue;
      if (!int8_kernel_runs(kernel)) throw std::invalid_argument("kernel '" + name + "' does not run on this CPU");
      return set_int8_kernel(k);
    }
    throw std::invalid_argument("unknown int8 kernel '" + name +
                                "' (int8_scalar, int8_avx2, int8_avx_vnni, int8_avx512_vnni or auto)");
  }, py::arg("kernel"), "Forces the int8 kernel of models compiled afterwards ('auto' lifts it).");
  t.def("peak_gflops", [](const std::string& name, double seconds) {
    for (int k = 0; k < 3; ++k) {
      const auto kernel = static_cast<DenseKernel>(k);
      if (name != dense_kernel_name(kernel)) continue;
      if (kernel != DenseKernel::Fp32 && static_cast<int>(bf16_kernel_available()) < k)
        throw std::invalid_argument("kernel '" + name + "' is not available on this machine");
      py::gil_scoped_release release;
      return peak_gflops(kernel, seconds);
    }
    throw std::invalid_argument("unknown kernel '" + name + "' (amx_bf16, avx512_bf16 or fp32)");
  }, py::arg("kernel"), py::arg("seconds") = 0.2, "One core's measured peak GFLOP/s for a kernel's instructions.");
  t.def("mission_config", [](const py::dict& config) { return config_as_python(to_config(config)); },
        py::arg("config"), "The field-table values the engine fills from an engine_config() dict, read back.");
  t.def("dense_tanh", [](const FloatArray& x) {
    py::array_t<float> out(x.size());
    for (py::ssize_t i = 0; i < x.size(); ++i) out.mutable_data()[i] = dense_tanh(x.data()[i]);
    return out;
  }, py::arg("x"), "tanh as the policy stage computes it.");
}

}  // namespace swarm::bindings
