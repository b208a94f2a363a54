#pragma once
// What a body touches with: the shape kinds that index the contact table
// (contact_points.hpp), and a clump's members.
#include <cstdint>

#include "polydem/geometry/types.hpp"

namespace polydem {

/// What a body touches with: the rows and columns of the table.
enum class ShapeKind : std::uint8_t {
  polyhedron,  ///< a ConvexShape
  sphere,      ///< a ball of radius `radius`
  clump,       ///< a rigid union of spheres (member centres and radii in the body frame)
};
inline constexpr int kShapeKindCount = 3;

/// A clump member in the body (principal) frame [m].
struct ClumpMember {
  Vec3 centre = Vec3::Zero();
  double radius = 0;
};

}  // namespace polydem
