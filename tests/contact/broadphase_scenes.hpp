#pragma once
// Random polydisperse body sets for the broadphase tests.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "polydem/contact/body_bounds.hpp"
#include "polydem/util/random.hpp"

namespace polydem::test {

struct SphereSet {
  std::vector<Vec3> centres;
  std::vector<double> radii;
  double min_radius = 0.0;
  BodyBounds bounds() const { return BodyBounds::spheres(centres, radii); }
};

/// n spheres, radii log-uniform in [r, size_ratio * r], centres uniform in a
/// cube sized so that the radii's total ball volume is `solid_fraction` of it
/// (balls may overlap: this is about box density, not a packing).
inline SphereSet random_spheres(std::size_t n, double size_ratio, double solid_fraction, std::uint64_t seed,
                                double r = 0.01) {
  Random rng(seed);
  SphereSet s;
  s.min_radius = r;
  double volume = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ri = r * std::exp(rng.uniform() * std::log(size_ratio));
    s.radii.push_back(ri);
    volume += 4.0 / 3.0 * std::numbers::pi * ri * ri * ri;
  }
  const double side = std::cbrt(volume / solid_fraction);
  for (std::size_t i = 0; i < n; ++i)
    s.centres.push_back(Vec3(rng.uniform(-side, side), rng.uniform(-side, side), rng.uniform(-side, side)) * 0.5);
  return s;
}

/// Moves every centre by a random vector with components in (-step, step).
inline void jiggle(SphereSet& s, double step, Random& rng) {
  for (Vec3& c : s.centres) c += Vec3(rng.uniform(-step, step), rng.uniform(-step, step), rng.uniform(-step, step));
}

}  // namespace polydem::test
