#pragma once
// Multi-sphere clumps that approximate a convex polyhedron.
#include <vector>

#include "polydem/geometry/convex_shape.hpp"

namespace polydem {

struct ClumpSphere {
  Vec3 centre = Vec3::Zero();  ///< in the shape's body frame [m]
  double radius = 0;           ///< [m]
};

struct ClumpFit {
  std::vector<ClumpSphere> spheres;  ///< largest first; every sphere lies inside the shape
  /// Share of the polyhedron's sample points covered by the union of the spheres
  /// (a volume fraction estimate with resolution 1 / grid^3).
  double coverage = 0;
};

/// Greedy largest inscribed spheres: the interior is sampled at the cell centres
/// of a grid x grid x grid lattice over the bounding box. Each step takes the
/// uncovered sample x maximising min(depth(x), 2 gap(x)), with depth the
/// distance to the nearest face and gap the distance to the chosen spheres, and
/// adds the sphere of radius depth(x) (tangent to the nearest face, inside the
/// shape, overlapping the others by at most half its radius). The first sphere
/// is the largest sampled inscribed sphere. Stops after `count` spheres or when
/// every sample is covered. Deterministic. Requires count >= 1, grid >= 2.
ClumpFit fit_clump(const ConvexShape& shape, int count, int grid = 20);

}  // namespace polydem
