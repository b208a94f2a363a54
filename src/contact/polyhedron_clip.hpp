#pragma once
// Double-precision convex polyhedron as a list of polygons, clipped by planes.
// Internal to src/contact (used by the exact overlap and the wall contact).
#include <cstdint>
#include <vector>

#include "polydem/geometry/convex_shape.hpp"

namespace polydem::detail {

struct ClipPolyhedron {
  std::vector<Vec3> points;              ///< face corners, face after face
  std::vector<std::uint32_t> offsets{0}; ///< face f: points[offsets[f] .. offsets[f+1])
  std::vector<std::uint8_t> tags;        ///< per face: who it came from
  void clear() { points.clear(), offsets.assign(1, 0), tags.clear(); }
  std::size_t face_count() const { return tags.size(); }
  bool empty() const { return tags.empty(); }
};

/// Polyhedron of `shape` with vertices mapped by x -> R x + t, faces tagged `tag`.
void load(const ConvexShape& shape, const Mat3& R, const Vec3& t, std::uint8_t tag, ClipPolyhedron& out);

/// out = in cut by {n . x <= offset}; the cap face gets `tag`. Returns false
/// (out untouched) if nothing is removed; true with out empty if nothing is left. `scratch` is reused memory.
bool clip(const ClipPolyhedron& in, const Vec3& n, double offset, std::uint8_t tag, ClipPolyhedron& out,
          std::vector<Vec3>& scratch);

struct Moments {
  double volume = 0;
  Vec3 centroid = Vec3::Zero();
  Vec3 area_vector[2] = {Vec3::Zero(), Vec3::Zero()};  ///< sum of area * outward normal over faces tagged 0 / 1
};
Moments moments(const ClipPolyhedron& p);

}  // namespace polydem::detail
