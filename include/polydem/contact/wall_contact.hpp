#pragma once
// Polyhedron against a plane wall, exactly: the vertices below the plane with
// their depths, and the part of the polyhedron below the plane (its volume and
// centroid) for volume-based contact.
#include <cstdint>

#include "polydem/contact/contact_workspace.hpp"
#include "polydem/contact/support.hpp"

namespace polydem {

/// A wall is the half-space {x : normal . x <= offset} (world frame, normal
/// unit and pointing out of the wall into the free space).
struct WallContact {
  static constexpr int kMaxVertices = 64;
  /// Deepest vertex: max over vertices of offset - normal . x [m] (negative: the gap).
  double max_depth = 0.0;
  Vec3 deepest_point = Vec3::Zero();  ///< world [m]
  /// Vertices with depth > 0 (the first kMaxVertices of them; vertex_count is the total).
  int vertex_count = 0;
  std::uint32_t vertices[kMaxVertices];
  double depths[kMaxVertices];
  /// Volume of the polyhedron inside the wall [m^3] and its centroid (world).
  double volume = 0.0;
  Vec3 centroid = Vec3::Zero();
  /// Area of the polyhedron's section by the wall plane [m^2].
  double section_area = 0.0;
};

/// Vertex depths only (no clipping), no heap allocation. The same record as a
/// scan of all vertices in index order, found by walking the vertex graph
/// from the deepest vertex (ConvexShape::support from `hint`, e.g. the last
/// step's deepest vertex): O(vertices below the plane) for larger shapes.
WallContact wall_vertex_contact(const ConvexShape& shape, const Pose& pose, const Plane& wall,
                                std::uint32_t hint = 0);

/// Vertex depths and the clipped volume below the plane (double precision,
/// same clipper as exact_overlap; scratch in ws, no heap allocation once ws
/// has grown to the shape).
WallContact wall_contact(const ConvexShape& shape, const Pose& pose, const Plane& wall, ContactWorkspace& ws);

}  // namespace polydem
