#pragma once
// A polyhedral pebble: a sphere polyhedron cut by the paper's random planes,
// built exactly, with its exact mass properties, the volume of the true curved
// body and the double-precision simulation shape.
#include <cstdint>
#include <vector>

#include "polydem/geometry/convex_shape.hpp"
#include "polydem/geometry/cutting_planes.hpp"
#include "polydem/geometry/exact_polyhedron.hpp"
#include "polydem/geometry/mass_properties.hpp"
#include "polydem/geometry/sphere_mesh.hpp"

namespace polydem {

struct ParticleSpec {
  SphereSpec sphere;
  CutSpec cuts;
  /// The exact construction happens at unit radius and is scaled exactly. Its
  /// inputs (unit-sphere vertices, plane normals and offsets) are first snapped
  /// to multiples of 2^-grid_bits (0: no snapping). Snapping moves inputs by at
  /// most 2^-(grid_bits+1) of the radius and keeps the rationals small, which is
  /// what makes exact construction fast; the snapped planes are recorded, so the
  /// polyhedron is exactly the intersection of the recorded half-spaces.
  int grid_bits = 30;
  ShapeCleanup cleanup;
  /// Also compute the volume of the true curved body (ball cut by the same planes).
  bool curved_volume = true;
};

struct CutParticle {
  double radius = 0.0;      ///< radius of the sphere before cutting [m]
  std::uint64_t seed = 0;   ///< seed of this particle's random stream
  /// As drawn (unit normals, zeta). A plane that would leave nothing (only
  /// possible with zeta = 1 and 4+ planes) is drawn again from the same stream.
  std::vector<CuttingPlane> planes;
  std::vector<HalfSpace> half_spaces;  ///< exactly what was cut, unit radius: normal . x <= offset
  int effective_cuts = 0;   ///< planes that removed material
  /// Exact mass properties in the construction frame (sphere centre at the
  /// origin) [m^3, m, m^5 per unit density].
  MassProperties props;
  double uncut_volume = 0.0;   ///< exact volume of the uncut sphere polyhedron [m^3]
  double curved_volume = 0.0;  ///< ball cut by the same planes [m^3] (0 if not asked for)
  double ball_volume = 0.0;    ///< 4/3 pi R^3 [m^3]
  ConvexShape shape;           ///< simulation shape in the principal frame [m]
  ShapeConversionReport conversion;
};

/// Builds particles of one specification. The uncut sphere is built once;
/// make() is const and thread-safe.
class ParticleFactory {
 public:
  explicit ParticleFactory(ParticleSpec spec);

  /// The particle of sphere radius `radius` [m] whose planes come from
  /// Random(seed). The same spec, radius and seed give a bit-identical result.
  CutParticle make(double radius, std::uint64_t seed) const;

  const ParticleSpec& spec() const { return spec_; }
  /// Exact volume of the uncut sphere polyhedron at unit radius.
  double unit_uncut_volume() const { return unit_uncut_volume_; }

 private:
  ParticleSpec spec_;
  ExactPolyhedron unit_sphere_;
  double unit_uncut_volume_ = 0.0;
};

/// Rounds x to the nearest multiple of 2^-bits (bits <= 0: unchanged).
double snap_to_grid(double x, int bits);

}  // namespace polydem
