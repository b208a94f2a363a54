#pragma once
// The volume-validation study: how much volume the paper's cutting scheme
// really removes, from exact polyhedra and exact curved bodies, against the
// paper's estimate (Eq. 5-13) and its 0.8 correction factor.
#include <cstdint>
#include <vector>

#include "polydem/geometry/cut_particle.hpp"
#include "polydem/geometry/paper_estimate.hpp"

namespace polydem {

struct ValidationSpec {
  ParticleSpec particle;   ///< default: 3 planes, zeta in {0.3, 0.4, 0.5}, Eq. 4 normals
  int particles = 1000;    ///< number of cut particles
  double radius = 0.01;    ///< sphere radius [m] (the fractions are scale-free)
  std::uint64_t seed = 1;  ///< particle i uses stream_seed(seed, i)
};

struct Summary {
  double mean = 0, sd = 0, min = 0, max = 0;
};

struct ValidationResult {
  ValidationSpec spec;
  PaperEstimate paper;
  /// Removed fraction of the polyhedral particles, 1 - V_cut / V_uncut
  /// (relative to the uncut tessellation), over the particles.
  Summary removed;
  /// Removed fraction of the true curved bodies, 1 - V_curved / (4/3 pi R^3).
  Summary curved_removed;
  /// removed.mean / p_all and curved_removed.mean / p_all: the factor that
  /// would replace the paper's 0.8.
  double implied_coefficient = 0;
  double curved_implied_coefficient = 0;
  /// If the caps never overlapped: sum over planes of the mean cap volume fraction.
  double independent_caps = 0;
  double mean_effective_cuts = 0;
  double uncut_to_ball = 0;  ///< V_uncut / V_ball of the tessellation
  double seconds = 0;        ///< wall time of the run
};

/// Runs the study (in parallel; the result does not depend on the thread count).
ValidationResult run_volume_validation(const ValidationSpec& spec);

}  // namespace polydem
