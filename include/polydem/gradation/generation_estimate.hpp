#pragma once
// What generate_library will need, known before it draws a single size: the
// expected particle counts from the class targets and the mean nominal mass
// of the within-class distribution, and the memory they take.
#include <cstddef>
#include <vector>

#include "polydem/gradation/generator.hpp"

namespace polydem {

/// A library holds at most this many particles (particle ids are 32-bit).
inline constexpr double kMaxLibraryParticles = 4294967295.0;

struct GenerationEstimate {
  double library_particles = 0;  ///< expected particles in the library (chosen mode)
  double particles_built = 0;    ///< expected candidates built (all modes that are built)
  double bytes = 0;              ///< expected peak memory of generate_library [bytes]
};

/// Expected counts: class c needs target_c / (rho pi E[d^3] / 6) particles by
/// nominal mass, with E[d^3] exact for the within-class distribution; the
/// paper mode, and the exact mode with sphere sizes (V = (1 - P) pi d^3 / 6 on
/// average), need 1 / (1 - P) times that. The estimate is good to a few tens
/// of percent (the exact volume ratio is measured, not known, beforehand).
/// Memory per built candidate was measured on Table 1 (see the .cpp).
GenerationEstimate estimate_generation(const GenerateSettings& s);

/// A class whose share of the amount is less than one particle of the class.
struct ClassShortfall {
  std::size_t index = 0;       ///< into s.gradation.classes
  double target_mass = 0;      ///< fraction x solid mass [kg]
  double particle_mass = 0;    ///< rho pi E[d^3] / 6 of the within-class distribution [kg]
  double smallest_mass = 0;    ///< rho pi a^3 / 6 at the class's lowest drawn size a [kg]
  double amount_factor = 0;    ///< particle_mass / target_mass: the amount must grow by this
};

/// Every class with target_mass < particle_mass (by nominal, uncut sphere
/// mass): it cannot hold one particle on average, and gets none when its first
/// drawn particle weighs more than twice its share (the nearest-prefix rule),
/// so the library falls short of the target by about that class's share.
std::vector<ClassShortfall> classes_short_of_one_particle(const GenerateSettings& s);

}  // namespace polydem
