#pragma once
// Exact convex polyhedra. Coordinates are exact rationals (CGAL/GMP); nothing
// is rounded until the result is asked for in double precision. CGAL itself is
// confined to src/geometry/exact_*.cpp: this header exposes plain types only.
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "polydem/geometry/convex_shape.hpp"
#include "polydem/geometry/mass_properties.hpp"
#include "polydem/geometry/types.hpp"

namespace polydem {

/// A half-space {x : normal . x <= offset} given by double coefficients that are
/// taken as exact (the plane is exactly the one these doubles describe; the
/// normal need not be unit length).
struct HalfSpace {
  Vec3 normal;
  double offset;
};

/// Options for turning an exact polyhedron into a simulation shape.
struct ShapeCleanup {
  /// Vertices closer than this fraction of the bounding radius are merged.
  double weld_tolerance = 1e-9;
  /// Adjacent hull triangles within this distance (fraction of the bounding
  /// radius) of each other's plane are merged into one polygonal face.
  double coplanar_tolerance = 1e-10;
};

struct ShapeConversionReport {
  std::size_t exact_vertices = 0;
  std::size_t shape_vertices = 0;
  std::size_t shape_faces = 0;
  /// (V_shape - V_exact) / V_exact: what rounding and clean-up changed.
  double relative_volume_change = 0.0;
};

class ExactPolyhedron {
 public:
  ExactPolyhedron();
  ~ExactPolyhedron();
  ExactPolyhedron(const ExactPolyhedron&);
  ExactPolyhedron& operator=(const ExactPolyhedron&);
  ExactPolyhedron(ExactPolyhedron&&) noexcept;
  ExactPolyhedron& operator=(ExactPolyhedron&&) noexcept;

  /// Exact convex hull of points (taken as exact). Throws std::invalid_argument
  /// if the points are not full-dimensional.
  static ExactPolyhedron hull(std::span<const Vec3> points);
  /// A polyhedron given by vertices and outward CCW faces (checked for
  /// closedness and convexity; throws std::invalid_argument otherwise).
  static ExactPolyhedron from_faces(std::span<const Vec3> vertices,
                                    std::span<const std::vector<int>> faces);

  /// Intersects with the half-space in place, exactly. Returns false (and leaves
  /// the polyhedron unchanged) if the plane does not cut it; throws
  /// std::domain_error if nothing would remain.
  bool clip(const HalfSpace& h);

  bool empty() const;
  std::size_t vertex_count() const;
  std::size_t face_count() const;

  /// Exact volume, centroid and inertia tensor of the polyhedron scaled by
  /// `scale` about the origin (scaling done exactly), each rounded to nearest
  /// double only at the end; principal frame computed from the rounded tensor.
  MassProperties mass_properties(double scale = 1.0) const;

  /// Vertices (scaled by `scale`) rounded to nearest double, in the frame
  /// x' = axes^T (scale x - origin); `scale x - origin` is formed exactly.
  std::vector<Vec3> rounded_vertices(const Vec3& origin = Vec3::Zero(), const Mat3& axes = Mat3::Identity(),
                                     double scale = 1.0) const;

  /// Faces as vertex-index loops (CCW seen from outside).
  std::vector<std::vector<int>> faces() const;

  /// The simulation shape in the principal frame of `props` (centroid at the
  /// origin, principal axes along x, y, z), cleaned up as `cleanup` allows.
  /// `props` must come from mass_properties(scale) with the same scale.
  ConvexShape to_convex_shape(const MassProperties& props, const ShapeCleanup& cleanup = {},
                              ShapeConversionReport* report = nullptr, double scale = 1.0) const;

  /// Checks closedness, outward orientation and strict convexity exactly.
  bool is_valid_exact() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Mass properties of a closed polyhedron in double precision (for shapes that
/// have no exact counterpart, e.g. test fixtures and loaded libraries).
MassProperties mass_properties(const ConvexShape& shape);

}  // namespace polydem
