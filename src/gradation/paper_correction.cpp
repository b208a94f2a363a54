#include "polydem/gradation/paper_correction.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "polydem/geometry/paper_estimate.hpp"

namespace polydem {

PaperCorrection paper_correction(double mean_zeta, int planes, double factor) {
  if (!(mean_zeta > 0 && mean_zeta <= 1))
    throw std::invalid_argument("mean zeta " + std::to_string(mean_zeta) + ": expected a value in (0, 1]");
  if (planes < 0) throw std::invalid_argument("plane count " + std::to_string(planes) + ": expected >= 0");
  if (!(factor >= 0) || !std::isfinite(factor))
    throw std::invalid_argument("paper correction factor " + std::to_string(factor) + ": expected >= 0");
  const PaperEstimate e = paper_estimate(mean_zeta, planes, factor);  // Eq. 5-13
  PaperCorrection c;
  c.of_ratio = e.of_ratio;
  c.alpha = e.alpha;
  c.p_cut = e.p_cut;
  c.p_all = e.p_all;
  c.p = e.p_corrected;
  c.p3 = e.p3;
  if (!(c.p < 1))
    throw std::invalid_argument("the paper's correction removes " + std::to_string(100 * c.p) +
                                " % of the volume for these planes: expected less than 100 %");
  return c;
}

}  // namespace polydem
