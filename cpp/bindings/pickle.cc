// save_state/load_state: one visitor lists every state field once, and a writer or a reader walks it, so
// the two cannot disagree about the layout. Fields are written as their native bytes (the bytes are for
// this engine build, as a pickled episode continues on the engine that pickled it).
#include "pickle.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <type_traits>

namespace swarm::bindings {
namespace {

constexpr uint32_t kMagic = 0x53574d44;  // "SWMD"
constexpr uint32_t kFormat = 2;          // bump when the visitor's field list (or a field's type) changes

class Writer {
 public:
  std::string out;
  template <class T>
  void scalar(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    out.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  template <class T>
  void vector(const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    scalar(static_cast<uint64_t>(values.size()));
    out.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }
  template <class M>
  void matrix(const M& m) {
    scalar(static_cast<int64_t>(m.rows()));
    scalar(static_cast<int64_t>(m.cols()));
    out.append(reinterpret_cast<const char*>(m.data()), static_cast<size_t>(m.size()) * sizeof(typename M::Scalar));
  }
};

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  template <class T>
  void scalar(T& value) {
    take(&value, sizeof(T));
  }
  template <class T>
  void vector(std::vector<T>& values) {
    uint64_t n = 0;
    scalar(n);
    if (n > (bytes_.size() - at_) / std::max<size_t>(1, sizeof(T))) fail();
    values.resize(n);  // within the capacity make_data reserved, where it reserved (events)
    take(values.data(), n * sizeof(T));
  }
  template <class M>
  void matrix(M& m) {
    int64_t rows = 0, cols = 0;
    scalar(rows);
    scalar(cols);
    // The sizes are the Model's: a matrix of another size means bytes of another mission.
    if (rows != m.rows() || cols != m.cols()) fail();
    take(m.data(), static_cast<size_t>(m.size()) * sizeof(typename M::Scalar));
  }
  bool finished() const { return at_ == bytes_.size(); }

 private:
  void take(void* to, size_t n) {
    if (n > bytes_.size() - at_) fail();
    if (n) std::memcpy(to, bytes_.data() + at_, n);
    at_ += n;
  }
  [[noreturn]] static void fail() {
    throw std::invalid_argument("the pickled episode does not fit this mission's compiled model");
  }
  const std::string& bytes_;
  size_t at_ = 0;
};

// Calls io.scalar / io.vector / io.matrix on every state field of `d`, in one fixed order.
template <class IO, class D>
void visit(IO& io, D& d) {
  io.scalar(d.time);
  io.scalar(d.steps);
  io.scalar(d.done);
  io.matrix(d.pos);
  io.matrix(d.vel);
  io.matrix(d.att);
  io.matrix(d.prev_pos);
  io.vector(d.alive);
  io.vector(d.failed);
  io.matrix(d.motion_state);
  io.matrix(d.controller_state);
  io.matrix(d.autonomy_state);
  io.matrix(d.weapon_state);
  io.matrix(d.health);
  io.matrix(d.controls);
  io.matrix(d.cmd.heading);
  io.matrix(d.cmd.altitude);
  io.matrix(d.cmd.speed);
  io.matrix(d.cmd.target);
  io.vector(d.cmd.has_target);
  io.vector(d.cmd.fire);
  io.vector(d.agent_rng);  // xoshiro256** states: each stream continues where it was
  io.vector(d.events);
  io.vector(d.stats);
  io.vector(d.group_stats);
  io.scalar(d.next_entry);
  io.vector(d.sweep.order);
  io.scalar(d.sweep.count);
  io.scalar(d.sweep.axis);
  io.vector(d.sweep.lo);
  io.vector(d.sweep.hi);
  for (auto& g : d.grids) {
    io.scalar(g.x0), io.scalar(g.y0), io.scalar(g.cell);
    io.scalar(g.nx), io.scalar(g.ny), io.scalar(g.max_cells), io.scalar(g.n_items);
    io.vector(g.start);
    io.vector(g.items);
    io.matrix(g.item_pos);
    io.matrix(g.by_row);
    io.vector(g.cell_of);
  }
  io.scalar(d.grids_steps);
  io.scalar(d.grids_removals);
  io.matrix(d.obs);
  io.matrix(d.obs_frame);
  io.matrix(d.policy_out);
  io.matrix(d.action);
  for (auto& b : d.policy) {
    for (auto& layer : b.layers) {
      io.scalar(layer.in), io.scalar(layer.out), io.scalar(layer.k_pad);
      io.matrix(layer.weights);
      io.matrix(layer.bias);
      io.vector(layer.weights_bf16);
      io.scalar(layer.k_quad);
      io.vector(layer.weights_i8);
      io.vector(layer.row_scale);
      io.vector(layer.row_offset);
    }
    io.scalar(b.weights_id);
    io.vector(b.live);
    io.vector(b.live_copy);
    io.scalar(b.n_live);
  }
}

}  // namespace

std::string save_state(const Data& data) {
  Writer w;
  w.scalar(kMagic);
  w.scalar(kFormat);
  w.scalar(static_cast<int64_t>(data.alive.size()));
  visit(w, data);
  return std::move(w.out);
}

void load_state(const Model& model, Data& data, const std::string& bytes) {
  Reader r(bytes);
  uint32_t magic = 0, format = 0;
  int64_t n = 0;
  r.scalar(magic);
  r.scalar(format);
  if (magic != kMagic || format != kFormat)
    throw std::invalid_argument("the pickled episode was written by another engine version (format " +
                                std::to_string(format) + ", this engine reads " + std::to_string(kFormat) + ")");
  r.scalar(n);
  if (n != model.n_agent) throw std::invalid_argument("the pickled episode does not fit this mission's compiled model");
  visit(r, data);
  if (!r.finished()) throw std::invalid_argument("the pickled episode does not fit this mission's compiled model");
}

}  // namespace swarm::bindings
