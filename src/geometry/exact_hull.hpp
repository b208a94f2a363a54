#pragma once
// Internal: convex hull as polygonal faces (implemented with CGAL in exact_hull.cpp).
#include <span>
#include <unordered_map>
#include <vector>

#include "polydem/geometry/types.hpp"

namespace polydem::detail {

/// Hull of `points` (exact predicates on the doubles as given): vertices and
/// CCW-outward polygonal faces. Hull triangles are grown into faces from seed
/// triangles (in a canonical order): a neighbour joins when all its vertices
/// lie on the seed's plane, exactly or within `plane_tolerance` [m]. Numbering
/// is canonical (lexicographic vertex order).
/// Throws std::invalid_argument if the points are not full-dimensional.
void hull_faces(std::span<const Vec3> points, double plane_tolerance, std::vector<Vec3>& vertices,
                std::vector<std::vector<int>>& faces);

/// The cycle of a successor map (vertex -> next vertex along a face
/// boundary), starting at its smallest vertex. Throws std::logic_error naming
/// `what` unless the map is exactly one simple loop.
std::vector<int> chain_loop(const std::unordered_map<int, int>& next, const char* what);

}  // namespace polydem::detail
