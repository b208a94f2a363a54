#pragma once
// The paper's gradation correction (Eq. 5-13): a 2D estimate of the volume the
// cutting planes remove, carried over to 3D, with an empirical factor 0.8.
namespace polydem {

struct PaperCorrection {
  double of_ratio = 0;  ///< |OF| / R = 1 - mean zeta (the paper: 0.6)
  double alpha = 0;     ///< Eq. 5: sin(alpha) = |OF| / R [rad]
  double p_cut = 0;     ///< Eq. 6-9: segment area / circle area, as a fraction
  double p_all = 0;     ///< Eq. 11: planes * p_cut (the paper: 3 planes)
  double p = 0;         ///< Eq. 13: factor * p_all, the removed volume fraction
  double p3 = 0;        ///< Eq. 12: P1 P2, the paper's "non-overlap probability" (reported only)
  /// Target masses are inflated by this: 1 / (1 - p).
  double inflation() const { return 1.0 / (1.0 - p); }
};

/// Evaluates Eq. 5-13 (geometry/paper_estimate.hpp) for `planes` planes of mean cutting ratio `mean_zeta`
/// and the correction factor (the paper: 0.8). Eq. 8 as printed gives
/// S_BCDF = pi R^2 / 2 - 2 S_OFDE, the circular segment beyond the chord at
/// distance |OF|. Throws std::invalid_argument when p >= 1 (nothing would be
/// left) or inputs are out of range (mean_zeta in (0, 1], planes >= 0,
/// factor >= 0).
PaperCorrection paper_correction(double mean_zeta, int planes, double factor = 0.8);

}  // namespace polydem
