// World::save / restore: the whole state as a byte buffer (same build).
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "world_impl.hpp"

namespace polydem {
namespace {

constexpr std::uint64_t kMagic = 0x31444d5944594c50ull;  // "PLYDYMD1"

struct Writer {
  std::vector<std::byte> out;
  template <class T>
  void pod(const T& v) {
    const auto* p = reinterpret_cast<const std::byte*>(&v);
    out.insert(out.end(), p, p + sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod<std::uint64_t>(v.size());
    const auto* p = reinterpret_cast<const std::byte*>(v.data());
    out.insert(out.end(), p, p + sizeof(T) * v.size());
  }
};

struct Reader {
  std::span<const std::byte> in;
  std::size_t at = 0;
  void need(std::size_t n) {
    if (at + n > in.size()) throw std::invalid_argument("World::restore: buffer truncated (not a saved World)");
  }
  template <class T>
  void pod(T& v) {
    need(sizeof(T));
    std::memcpy(reinterpret_cast<void*>(&v), in.data() + at, sizeof(T));
    at += sizeof(T);
  }
  template <class T>
  void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    pod(n);
    if (n > in.size()) throw std::invalid_argument("World::restore: corrupt buffer (bad length)");
    need(n * sizeof(T));
    v.resize(n);
    if (n > 0) std::memcpy(reinterpret_cast<void*>(v.data()), in.data() + at, n * sizeof(T));
    at += n * sizeof(T);
  }
};

/// Sums the capacities of the arrays state_io and shape_io visit (World::memory_bytes).
struct Counter {
  std::size_t bytes = 0;
  template <class T>
  void pod(const T&) {}
  template <class T>
  void vec(const std::vector<T>& v) {
    bytes += v.capacity() * sizeof(T);
  }
};

template <class IO, class S>
void shape_io(IO& io, S& s) {
  io.vec(s.vertices);
  io.vec(s.face_offsets);
  io.vec(s.face_vertices);
  io.vec(s.face_planes);
  io.vec(s.adjacency_offsets);
  io.vec(s.adjacency);
  io.pod(s.bounding_radius);
}

// Every field of the state, in one order for both directions. Settings are
// plain data except nothing; scratch and the broadphase object are rebuilt.
template <class IO, class W>
void state_io(IO& io, W& w) {
  io.pod(w.settings);
  io.vec(w.members);
  io.vec(w.max_face_area);
  io.vec(w.lever_arm2);
  io.vec(w.contact_radius);
  io.vec(w.kind);
  io.vec(w.shape_kind);
  io.vec(w.shape_index);
  io.vec(w.member_count);
  io.vec(w.radius0);
  io.vec(w.scale);
  io.vec(w.mass0);
  io.vec(w.inertia0);
  io.vec(w.isotropic);
  io.vec(w.x);
  io.vec(w.v);
  io.vec(w.q);
  io.vec(w.p);
  io.vec(w.rot);
  io.vec(w.omega);
  io.vec(w.force);
  io.vec(w.torque);
  io.vec(w.contact_force);
  io.vec(w.applied_force);
  io.vec(w.applied_torque);
  io.vec(w.radius);
  io.vec(w.inv_mass);
  io.vec(w.inertia);
  io.vec(w.walls);
  io.vec(w.pairs);
  io.vec(w.slots);
  io.vec(w.wall_slots);
  io.vec(w.slot_holds);
  io.vec(w.wall_slot_holds);
  io.vec(w.x_ref);
  io.vec(w.r_ref);
  io.vec(w.wall_ref);
  io.pod(w.list_valid);
  io.pod(w.forces_valid);
  io.pod(w.skin_used);
  io.pod(w.time);
  io.pod(w.steps);
  io.pod(w.dt_used);
  io.pod(w.zeta);
  io.pod(w.energy);
  io.vec(w.wall_force_prev);
  io.vec(w.wall_disp);
  io.vec(w.driven_force_prev);
  io.vec(w.driven_disp);
}

/// The layout of what state_io writes as raw bytes: a saved World restores
/// only into a build whose Impl and element types have the same sizes (a
/// PairSlot that grew would otherwise be read shifted, without an error).
std::uint64_t layout_code() {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the sizes
  for (std::uint64_t v : {sizeof(World::Impl), sizeof(PairSlot), sizeof(BodyPair), sizeof(Wall), sizeof(ContactCache),
                          sizeof(EnergyTerms), sizeof(WorldSettings), sizeof(PersistentManifold)})
    for (int k = 0; k < 8; ++k) h = (h ^ ((v >> (8 * k)) & 0xFF)) * 1099511628211ull;
  return h;
}

}  // namespace


std::size_t World::memory_bytes() const {
  const Impl& w = *impl_;
  Counter c;
  state_io(c, w);
  c.bytes += w.scaled_shapes.capacity() * sizeof(ConvexShape);
  for (const auto& s : w.scaled_shapes) {
    shape_io(c, s);
    c.vec(s.normal_radius), c.vec(s.normal_soa);  // derived, not saved
  }
  return c.bytes;
}

std::vector<std::byte> World::save() const {
  Writer wr;
  wr.pod(kMagic);
  wr.pod<std::uint64_t>(layout_code());
  const Impl& w = *impl_;
  // settings hold only plain data (numbers and enums)
  state_io(wr, w);
  wr.pod<std::uint64_t>(w.shapes.size());
  for (const auto& s : w.shapes) shape_io(wr, s);
  wr.pod<std::uint64_t>(w.scaled_shapes.size());
  for (const auto& s : w.scaled_shapes) shape_io(wr, s);
  return std::move(wr.out);
}

void World::restore(std::span<const std::byte> bytes) {
  Reader rd{bytes};
  std::uint64_t magic = 0, size = 0;
  rd.pod(magic);
  rd.pod(size);
  if (magic != kMagic || size != layout_code())
    throw std::invalid_argument("World::restore: not a World saved by this build (magic or layout differs)");
  auto w = std::make_unique<Impl>();
  state_io(rd, *w);
  std::uint64_t n = 0;
  rd.pod(n);
  if (n > bytes.size()) throw std::invalid_argument("World::restore: corrupt buffer");
  w->shapes.resize(n);
  for (auto& s : w->shapes) shape_io(rd, s), s.compute_normal_data();  // derived, not stored
  rd.pod(n);
  if (n > bytes.size()) throw std::invalid_argument("World::restore: corrupt buffer");
  w->scaled_shapes.resize(n);
  for (auto& s : w->scaled_shapes) shape_io(rd, s), s.compute_normal_data();
  if (rd.at != bytes.size()) throw std::invalid_argument("World::restore: trailing bytes (not a saved World)");
  impl_ = std::move(w);
}

}  // namespace polydem
