#pragma once
// The simulation shape: a double-precision convex polyhedron in its own body
// frame. This is what contact detection and dynamics work with; it is produced
// from an exact polyhedron by to_convex_shape() (exact_polyhedron.hpp) or
// built directly from points by ConvexShape::from_points().
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "polydem/geometry/types.hpp"

namespace polydem {

struct ConvexShape {
  /// Vertex positions in the body frame [m].
  std::vector<Vec3> vertices;
  /// Face f has vertices face_vertices[face_offsets[f] .. face_offsets[f+1]),
  /// counter-clockwise seen from outside. face_offsets.size() == faces + 1.
  std::vector<std::uint32_t> face_offsets{0};
  std::vector<std::uint32_t> face_vertices;
  /// Outward unit normal and offset of each face.
  std::vector<Plane> face_planes;
  /// Neighbours of vertex v: adjacency[adjacency_offsets[v] .. adjacency_offsets[v+1]).
  std::vector<std::uint32_t> adjacency_offsets{0};
  std::vector<std::uint32_t> adjacency;
  /// Per face f: half the smallest distance |n_f - n_g| between its unit
  /// normal and any other face's (0 when another face has the same normal).
  /// A unit direction d with |d - n_f| < normal_radius[f] has f as its unique
  /// most aligned face. Derived from face_planes by finalize().
  std::vector<double> normal_radius;
  /// The face normals as structure of arrays: x of all faces, then y, then z
  /// (3 x faces values; for vectorised scans). Derived by finalize().
  std::vector<double> normal_soa;
  /// max |v| over the vertices: radius of the body-frame bounding sphere [m].
  double bounding_radius = 0.0;

  std::size_t vertex_count() const { return vertices.size(); }
  std::size_t face_count() const { return face_planes.size(); }
  std::span<const std::uint32_t> face(std::size_t f) const {
    return {face_vertices.data() + face_offsets[f], face_offsets[f + 1] - face_offsets[f]};
  }
  std::span<const std::uint32_t> neighbours(std::size_t v) const {
    return {adjacency.data() + adjacency_offsets[v], adjacency_offsets[v + 1] - adjacency_offsets[v]};
  }

  /// Index of a vertex maximising direction . v. Hill-climbs over the vertex
  /// adjacency from `hint` (a previous answer makes it O(1) for small motions);
  /// shapes with few vertices are scanned linearly. The maximum is global
  /// because the shape is convex. `direction` need not be normalised. The
  /// shape must have vertices.
  std::uint32_t support(const Vec3& direction, std::uint32_t hint = 0) const;

  /// Recomputes face planes, normal radii, adjacency and bounding radius from
  /// vertices and faces.
  void finalize();
  /// Recomputes normal_radius and normal_soa from face_planes alone
  /// (O(F log F) typical).
  void compute_normal_data();

  /// Closed, convex, outward-oriented and finite, within `tolerance` relative
  /// to the bounding radius. On failure returns false and describes why in `why`.
  bool is_valid(std::string* why = nullptr, double tolerance = 1e-9) const;

  /// Volume [m^3] by the divergence theorem (double precision).
  double volume() const;
  /// Surface area [m^2].
  double surface_area() const;

  /// Convex hull of `points` (CGAL, exact predicates) with hull triangles
  /// merged into polygonal faces when all their vertices lie on a seed
  /// triangle's plane, exactly or within `plane_tolerance` [m]. Vertices are used as
  /// given (no frame change). Throws std::invalid_argument for degenerate input.
  static ConvexShape from_points(std::span<const Vec3> points, double plane_tolerance = 0.0);
};

}  // namespace polydem
