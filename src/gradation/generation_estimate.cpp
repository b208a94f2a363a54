#include "polydem/gradation/generation_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace polydem {

namespace {

/// E[d^3] of the within-class distribution on [a, b].
double mean_cube(double a, double b, WithinClass w) {
  switch (w) {
    case WithinClass::uniform: return (b * b * b * b - a * a * a * a) / (4 * (b - a));
    case WithinClass::log_uniform: return (b * b * b - a * a * a) / (3 * std::log(b / a));
    case WithinClass::mass_log: return 3 * std::log(b / a) / (1 / (a * a * a) - 1 / (b * b * b));
  }
  return b * b * b;
}

// Peak resident memory per built candidate, measured with /usr/bin/time -v on
// polygen generate --gradation samples/gradation/table1.toml (all modes built,
// exact mode kept; RSS minus the 18.5 MB of a run that builds nothing):
//   --sphere-resolution 1 (42 sphere vertices),  --mass 20: 2797 built, 11.0 kB each
//   --sphere-resolution 2 (162 vertices),        --mass 20: 2797 built, 30.8 kB each
//   --sphere-resolution 3 (642 vertices),        --mass 10: 1420 built, 102 kB each
// A line above all three: 7 kB + 150 B per sphere vertex (it includes the
// library's copy of the kept particles and the descriptor work buffers).
constexpr double kBytesPerCandidate = 7e3;
constexpr double kBytesPerSphereVertex = 150;
// Uncut spheres: the candidate and library records only (sizeof Candidate +
// LibraryParticle, rounded up).
constexpr double kBytesPerSphere = 2e3;
constexpr double kBytesPerClumpSphere = 64;

}  // namespace

GenerationEstimate estimate_generation(const GenerateSettings& s) {
  GenerationEstimate e;
  const bool polyhedral = s.representation != Representation::sphere;
  const double p = polyhedral ? paper_correction(mean_zeta(s.particle.cuts), s.particle.cuts.plane_count, s.paper_factor).p
                              : 0.0;
  const double inflation = p < 1 ? 1 / (1 - p) : HUGE_VAL;
  double nominal = 0;  // particles by nominal mass
  for (const SizeClass& c : s.gradation.classes) {
    const double a = c.lower * (1 + s.class_margin), b = c.upper * (1 - s.class_margin);
    if (!(a > 0 && a < b)) continue;
    nominal += c.fraction * s.amount.solid_mass / (s.density * std::numbers::pi / 6 * mean_cube(a, b, s.within_class));
  }
  const bool sphere_sizes = polyhedral && s.size_by == SizeBy::sphere;
  const double exact = sphere_sizes ? nominal * inflation : nominal;
  e.library_particles = s.correction == Correction::none ? nominal : s.correction == Correction::paper ? nominal * inflation : exact;
  e.particles_built = std::max(e.library_particles, s.build_all_modes ? std::max(nominal * std::min(inflation, 3.0), exact) : 0.0);
  double per = kBytesPerSphere;
  if (polyhedral) per = kBytesPerCandidate + kBytesPerSphereVertex * sphere_vertex_count(s.particle.sphere);
  if (s.representation == Representation::clump) per += kBytesPerClumpSphere * s.clump_spheres;
  e.bytes = e.particles_built * per;
  return e;
}

std::vector<ClassShortfall> classes_short_of_one_particle(const GenerateSettings& s) {
  std::vector<ClassShortfall> out;
  for (std::size_t i = 0; i < s.gradation.classes.size(); ++i) {
    const SizeClass& c = s.gradation.classes[i];
    const double a = c.lower * (1 + s.class_margin), b = c.upper * (1 - s.class_margin);
    if (!(a > 0 && a < b) || !(c.fraction > 0)) continue;
    ClassShortfall f;
    f.index = i;
    f.target_mass = c.fraction * s.amount.solid_mass;
    f.particle_mass = s.density * std::numbers::pi / 6 * mean_cube(a, b, s.within_class);
    f.smallest_mass = s.density * std::numbers::pi / 6 * a * a * a;
    f.amount_factor = f.particle_mass / f.target_mass;
    if (f.target_mass < f.particle_mass) out.push_back(f);
  }
  return out;
}

}  // namespace polydem
