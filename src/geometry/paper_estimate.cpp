#include "polydem/geometry/paper_estimate.hpp"

#include <cmath>
#include <numbers>

namespace polydem {

PaperEstimate paper_estimate(double mean_zeta, int planes, double coefficient) {
  constexpr double pi = std::numbers::pi;
  PaperEstimate e;
  e.of_ratio = 1.0 - mean_zeta;
  e.alpha = std::asin(e.of_ratio);
  e.beta = std::asin(std::sqrt(std::max(0.0, 1.0 - e.of_ratio * e.of_ratio)));
  const double s_ofd = 0.5 * e.of_ratio * std::sin(e.beta);
  const double s_ode = 0.5 * e.alpha;
  e.s_ofde = s_ofd + s_ode;
  const double s_bcdf = 0.5 * pi - 2.0 * e.s_ofde;
  e.p_cut = s_bcdf / pi;
  e.p_all = planes * e.p_cut;
  const double p1 = (2.0 * e.alpha + pi) / (2.0 * pi);
  const double p2 = 4.0 * e.alpha / (2.0 * pi);
  e.p3 = p1 * p2;
  e.coefficient = coefficient;
  e.p_corrected = coefficient * e.p_all;
  return e;
}

double cap_volume_fraction(double zeta) { return zeta * zeta * (3.0 - zeta) / 4.0; }

}  // namespace polydem
