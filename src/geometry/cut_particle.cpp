#include "polydem/geometry/cut_particle.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "polydem/geometry/curved_body.hpp"

namespace polydem {

double snap_to_grid(double x, int bits) {
  if (bits <= 0) return x;
  return std::ldexp(std::nearbyint(std::ldexp(x, bits)), -bits);
}

ParticleFactory::ParticleFactory(ParticleSpec spec) : spec_(std::move(spec)) {
  validate(spec_.cuts);
  if (spec_.grid_bits < 0 || spec_.grid_bits > 60)
    throw std::invalid_argument("grid_bits must be in [0, 60], got " + std::to_string(spec_.grid_bits));
  std::vector<Vec3> pts = sphere_points(spec_.sphere, 1.0);
  for (Vec3& p : pts)
    for (int i = 0; i < 3; ++i) p[i] = snap_to_grid(p[i], spec_.grid_bits);
  unit_sphere_ = ExactPolyhedron::hull(pts);
  unit_uncut_volume_ = unit_sphere_.mass_properties().volume;
}

CutParticle ParticleFactory::make(double radius, std::uint64_t seed) const {
  if (!(radius > 0) || !std::isfinite(radius))
    throw std::invalid_argument("particle radius must be positive and finite");
  CutParticle p;
  p.radius = radius;
  p.seed = seed;
  Random rng(seed);
  ExactPolyhedron poly = unit_sphere_;
  std::vector<Plane> curved_planes;
  for (int k = 0; k < spec_.cuts.plane_count; ++k) {
    // A plane that would leave nothing (possible only when planes pass through
    // the centre, zeta = 1, four or more of them) is drawn again from the
    // same stream, so the particle stays reproducible.
    for (int attempt = 0;; ++attempt) {
      const CuttingPlane c = draw_cutting_plane(spec_.cuts, k, rng);
      HalfSpace h;
      for (int i = 0; i < 3; ++i) h.normal[i] = snap_to_grid(c.normal[i], spec_.grid_bits);
      h.offset = snap_to_grid(1.0 - c.zeta, spec_.grid_bits);
      bool cut;
      try {
        cut = poly.clip(h);
      } catch (const std::domain_error&) {
        if (attempt < 1000) continue;
        throw std::domain_error("cut particle: no plane keeps a solid after 1000 draws (seed " +
                                std::to_string(seed) + ")");
      }
      p.planes.push_back(c);
      p.half_spaces.push_back(h);
      if (cut) ++p.effective_cuts;
      const double len = h.normal.norm();
      curved_planes.push_back({h.normal / len, h.offset / len * radius});
      break;
    }
  }
  p.props = poly.mass_properties(radius);
  p.uncut_volume = unit_uncut_volume_ * radius * radius * radius;
  p.ball_volume = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  if (spec_.curved_volume) p.curved_volume = curved_body_volume(radius, curved_planes);
  p.shape = poly.to_convex_shape(p.props, spec_.cleanup, &p.conversion, radius);
  return p;
}

}  // namespace polydem

