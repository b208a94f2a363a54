#pragma once
// Critical time step of the explicit integrator.
//
// Translation: one body on one linear spring, dt_t = 2 sqrt(m / k) with
// k = kn (the largest contact stiffness). Rotation: a normal or tangential
// spring at lever arm r (the body's bounding radius) about the axis of least
// inertia, dt_r = 2 sqrt(I_min / (k r^2)). Viscous damping of ratio zeta
// lowers the central-difference limit to (2 / omega)(sqrt(1 + zeta^2) - zeta).
// The estimate is the minimum over bodies, times `safety`.
#include <cstdint>
#include <string>

namespace polydem {

struct TimeStepEstimate {
  double translation = 0;  ///< min over bodies of 2 sqrt(m / kn) [s]
  double rotation = 0;     ///< min over bodies of 2 sqrt(I_min / (kn r^2)) [s]
  double damping_factor = 1;  ///< sqrt(1 + zeta^2) - zeta (1 without viscous damping)
  double critical = 0;     ///< min(translation, rotation) * damping_factor [s]
  double safety = 0;       ///< factor applied
  double used = 0;         ///< the step the World uses [s]
  bool overridden = false; ///< true when the user fixed dt
  std::string limiting;    ///< which limit and body decided, in words
  std::uint32_t limiting_body = 0;  ///< the body that decided (0 when there are no free bodies)
};

/// Damping ratio of the linear spring-dashpot with restitution e in (0, 1].
double damping_ratio_from_restitution(double e);

}  // namespace polydem
