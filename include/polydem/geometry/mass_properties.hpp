#pragma once
// Mass properties of a homogeneous solid.
#include "polydem/geometry/types.hpp"

namespace polydem {

struct MassProperties {
  double volume = 0.0;               ///< [m^3]
  Vec3 centroid = Vec3::Zero();      ///< centre of mass in the input frame [m]
  /// Inertia tensor about the centroid, per unit density [m^5]
  /// (multiply by density [kg/m^3] to get kg m^2), axes of the input frame.
  Mat3 inertia = Mat3::Zero();
  /// Principal moments, ascending, per unit density [m^5].
  Vec3 principal_moments = Vec3::Zero();
  /// Columns are the principal axes (right-handed), matching principal_moments.
  Mat3 principal_axes = Mat3::Identity();
};

/// Fills principal_moments and principal_axes from inertia (self-adjoint
/// eigen-decomposition; axes are made right-handed and sign-normalised so
/// that the same tensor always gives the same frame).
void compute_principal_frame(MassProperties& props);

}  // namespace polydem
