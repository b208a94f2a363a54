#include "polydem/gradation/paper_correction.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace polydem {

PaperCorrection paper_correction(double mean_zeta, int planes, double factor) {
  if (!(mean_zeta > 0 && mean_zeta <= 1))
    throw std::invalid_argument("mean zeta " + std::to_string(mean_zeta) + ": expected a value in (0, 1]");
  if (planes < 0) throw std::invalid_argument("plane count " + std::to_string(planes) + ": expected >= 0");
  if (!(factor >= 0) || !std::isfinite(factor))
    throw std::invalid_argument("paper correction factor " + std::to_string(factor) + ": expected >= 0");
  const double pi = std::numbers::pi;
  PaperCorrection c;
  c.of_ratio = 1 - mean_zeta;                  // |OF| / R
  c.alpha = std::asin(c.of_ratio);             // Eq. 5
  const double sin_beta = std::sqrt(1 - c.of_ratio * c.of_ratio);  // Eq. 7
  const double s_ofd = 0.5 * c.of_ratio * sin_beta;  // Eq. 6, per R^2
  const double s_ode = 0.5 * c.alpha;                // Eq. 6, per R^2
  const double s_bcdf = 0.5 * pi - 2 * (s_ofd + s_ode);  // Eq. 8, per R^2
  c.p_cut = s_bcdf / pi;                        // Eq. 9
  c.p_all = planes * c.p_cut;                   // Eq. 11
  c.p = factor * c.p_all;                       // Eq. 13
  c.p3 = (2 * c.alpha + pi) / (2 * pi) * (4 * c.alpha / (2 * pi));  // Eq. 12
  if (!(c.p < 1))
    throw std::invalid_argument("the paper's correction removes " + std::to_string(100 * c.p) +
                                " % of the volume for these planes: expected less than 100 %");
  return c;
}

}  // namespace polydem
