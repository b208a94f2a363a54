#pragma once
// How much solid a library holds: a mass, or a box filled at a given porosity.
#include <optional>
#include <string>

#include "polydem/geometry/types.hpp"

namespace polydem {

struct SolidAmount {
  double solid_volume = 0;  ///< [m^3]
  double solid_mass = 0;    ///< [kg]
  std::optional<Vec3> box;  ///< box dimensions [m] if given by a box
  double porosity = -1;     ///< n in [0, 1) if given by a box, else -1
  std::string summary;      ///< e.g. "box 0.3 x 0.3 x 0.2 m, e = 0.35: V_s = 0.01333 m^3, 35.33 kg"
};

/// A target solid mass [kg] at density [kg/m^3]. Throws std::invalid_argument
/// (message names the value) unless mass > 0 and density > 0, both finite.
SolidAmount amount_from_mass(double mass, double density);

/// A box L x W x H [m] at porosity n in [0, 1): V_s = V_box (1 - n).
/// Throws std::invalid_argument on non-positive sides or n outside [0, 1).
SolidAmount amount_from_box(const Vec3& box, double porosity, double density);

/// Void ratio e >= 0 as porosity: n = e / (1 + e) (so V_s = V_box / (1 + e)).
/// Throws std::invalid_argument for negative or non-finite e.
double porosity_from_void_ratio(double void_ratio);

/// Parses "LxWxH" (metres, 'x' or '*' separated). Throws std::invalid_argument.
Vec3 parse_box(const std::string& text);

}  // namespace polydem
