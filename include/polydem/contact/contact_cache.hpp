#pragma once
// Per-pair memory of the narrowphase, kept by the time-stepping loop between
// steps (one per broadphase pair). Plain data, 112 bytes, no heap: an array of
// these can be stored, copied and reset freely by any thread that owns the pair.
//
// The cache records the vertex and face counts of the shapes it was filled
// for; collide() and gjk() reset a cache whose record does not fit the shapes
// they are given, so a cache handed to the wrong pair costs a cold start, never
// an out-of-range index. (Two different shapes with equal counts pass the
// check; every cached index is then in range and the cached feature is only
// used under its certificate, so the answer stays exact.)
#include <cstdint>

#include "polydem/geometry/convex_shape.hpp"

namespace polydem {

/// Which feature pair of the Minkowski difference A - B carried the last
/// penetration: the facet of A - B whose plane gave the depth.
enum class ContactFeature : std::uint8_t {
  none,
  face_a,     ///< face index[0] of A against vertex index[1] of B
  face_b,     ///< vertex index[1] of A against face index[0] of B
  edge_edge,  ///< edge (index[0], index[1]) of A against edge (index[2], index[3]) of B
};

/// Outcome of the last query on the pair.
enum class CacheState : std::uint8_t { empty, separated, overlapping };

struct ContactCache {
  /// Last unit normal / separating direction, pointing from A to B, in A's
  /// body frame (so that a common rotation of the pair leaves it valid).
  Vec3 direction = Vec3::Zero();
  /// Vertex indices of the last GJK simplex (A and B), simplex_count of them.
  std::uint32_t simplex_a[4] = {0, 0, 0, 0};
  std::uint32_t simplex_b[4] = {0, 0, 0, 0};
  /// Feature indices, see ContactFeature.
  std::uint32_t feature_index[4] = {0, 0, 0, 0};
  /// Support hints (last support vertex of A and of B along the normal, and
  /// along its opposite: the far side used to certify a cached penetration).
  std::uint32_t hint_a = 0, hint_b = 0;
  std::uint32_t apex_a = 0, apex_b = 0;
  /// Reference / incident face candidates of contact_manifold(): the faces of
  /// A and of B most aligned with the last normal (kNoFace: none). Hints only:
  /// a face is used only under its normal-cone certificate, so any value is safe.
  static constexpr std::uint16_t kNoFace = 0xFFFF;
  std::uint16_t manifold_face_a = kNoFace, manifold_face_b = kNoFace;
  /// The faces of A and of B that the last clipped manifold used (state,
  /// with manifold_clipped: ManifoldSettings::face_keep_angle keeps them).
  std::uint16_t manifold_used_a = kNoFace, manifold_used_b = kNoFace;
  std::uint8_t simplex_count = 0;
  /// The last contact_manifold() on this cache clipped faces (state, not a
  /// hint: it selects ManifoldSettings::face_alignment_keep).
  std::uint8_t manifold_clipped = 0;
  ContactFeature feature = ContactFeature::none;
  CacheState state = CacheState::empty;

  /// Vertex and face counts of A and B when the cache was filled.
  std::uint32_t vertices_a = 0, faces_a = 0, vertices_b = 0, faces_b = 0;

  void reset() { *this = ContactCache{}; }
  /// True when the cache was recorded for shapes with the counts of a and b.
  bool fits(const ConvexShape& a, const ConvexShape& b) const {
    return vertices_a == a.vertex_count() && faces_a == a.face_count() && vertices_b == b.vertex_count() &&
           faces_b == b.face_count();
  }
  /// Resets the cache and records it for the pair (a, b).
  void bind(const ConvexShape& a, const ConvexShape& b) {
    reset();
    vertices_a = static_cast<std::uint32_t>(a.vertex_count()), faces_a = static_cast<std::uint32_t>(a.face_count());
    vertices_b = static_cast<std::uint32_t>(b.vertex_count()), faces_b = static_cast<std::uint32_t>(b.face_count());
  }
};

}  // namespace polydem

static_assert(sizeof(polydem::ContactCache) <= 120, "ContactCache is meant to stay small");
