#pragma once
// Particle libraries that follow a modelled sieve gradation.
//
// Every size class c has a fixed, infinite sequence of candidate particles:
// particle i has seed s = stream_seed(stream_seed(seed, c), i); its size is
// drawn from Random(stream_seed(s, 1)) and its planes from Random(s). The
// sequence does not depend on the correction mode, so each mode takes a prefix
// of the same sequence, chosen by its own rule:
//   none:  nominal masses rho pi d^3 / 6 (d the drawn size) summed to the target
//   paper: nominal masses summed to target / (1 - P), P from Eq. 5-13
//   exact: exact masses rho V summed to the target
// Each prefix is the one whose sum is nearest the (inflated) target, so a class
// misses its target by at most half of one particle's (nominal or exact) mass.
// Results are identical for any thread count.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "polydem/geometry/cut_particle.hpp"
#include "polydem/gradation/amount.hpp"
#include "polydem/gradation/conventions.hpp"
#include "polydem/gradation/curve.hpp"
#include "polydem/gradation/modelled.hpp"
#include "polydem/gradation/paper_correction.hpp"
#include "polydem/gradation/size_draw.hpp"
#include "polydem/gradation/particle_library.hpp"

namespace polydem {

struct GenerateSettings {
  GradationCurve curve;         ///< as read (recorded in the library)
  ModelledGradation gradation;  ///< classes and fine treatment
  SolidAmount amount;           ///< total solid mass of the library
  ParticleSpec particle;        ///< sphere tessellation and cutting planes
  double density = 2650;        ///< [kg/m^3]
  std::uint64_t seed = 1;
  SizeBy size_by = SizeBy::sieve;
  Correction correction = Correction::exact;
  WithinClass within_class = WithinClass::log_uniform;
  Representation representation = Representation::polyhedron;
  int clump_spheres = 8;
  double paper_factor = 0.8;    ///< Eq. 13
  /// Drawn sizes stay this relative margin inside the class bounds, so that a
  /// re-measured sieve size (accuracy ~1e-4) falls in the same class.
  double class_margin = 1e-3;
  /// true: build every candidate any mode's prefix needs, so the report's
  /// actual masses are exact for all three modes. false: build only the chosen
  /// mode's prefix; the other modes' masses beyond the built candidates are
  /// estimated with the class's measured ratio sum(V) / sum(pi d^3 / 6) and
  /// flagged in ModeOutcome::estimated.
  bool build_all_modes = true;
  std::string generator = "polydem";
  /// Called from worker threads (must be thread-safe): particles done, and the
  /// current estimate of the total.
  std::function<void(std::size_t done, std::size_t total)> progress;
};

/// What one correction mode produces in each class (prefix of the sequence).
struct ModeOutcome {
  std::vector<std::uint32_t> count;   ///< particles per class
  std::vector<double> nominal_mass;   ///< sum of rho pi d^3 / 6 [kg]
  std::vector<double> mass;           ///< sum of exact masses [kg]
  std::vector<std::uint8_t> estimated;  ///< 1 where `mass` includes estimated (unbuilt) particles
  double total_mass() const;
  std::uint32_t total_count() const;
};

struct GradationReport {
  std::vector<SizeClass> classes;
  std::vector<double> target_mass;  ///< per class [kg]
  double total_target = 0;          ///< [kg]
  PaperCorrection paper;            ///< Eq. 5-13 for the spec (p = 0 for spheres)
  ModeOutcome modes[3];             ///< indexed by Correction
  Correction chosen = Correction::exact;
  SizeBy size_by = SizeBy::sieve;
  /// The library (chosen mode) re-binned by each particle's sieve size; entry
  /// classes.size() holds the mass finer than the smallest class.
  std::vector<double> library_mass_by_sieve;
  std::size_t particles_built = 0;  ///< candidates built to evaluate all modes
  double mean_volume_ratio = 0;     ///< mean exact V / (pi d^3 / 6) over the built candidates
  std::string gradation_summary;
  std::string amount_summary;
};

struct GeneratedLibrary {
  ParticleLibrary library;
  GradationReport report;
};

/// Generates the library. Throws std::invalid_argument on bad settings.
GeneratedLibrary generate_library(const GenerateSettings& settings);

/// Index of the class containing `size` [m] (classes largest first, [lower,
/// upper)); classes.size() if below the smallest, -1 if above the largest.
long find_class(const std::vector<SizeClass>& classes, double size);

}  // namespace polydem
