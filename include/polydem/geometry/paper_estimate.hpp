#pragma once
// The paper's own estimate of the volume its cuts remove (Eq. 5-13): a 2D
// argument on a circle of radius R cut by a chord at distance |OF| = R (1 - mean
// zeta), carried over to 3D by Eq. 10-11 and corrected by an empirical factor.

namespace polydem {

struct PaperEstimate {
  double of_ratio = 0;     ///< |OF| / R = 1 - mean zeta
  double alpha = 0;        ///< Eq. 5: sin(alpha) = |OF| / R [rad]
  double beta = 0;         ///< Eq. 7: sin^2 alpha + sin^2 beta = 1 [rad]
  double s_ofde = 0;       ///< Eq. 6 area of OFDE / R^2
  double p_cut = 0;        ///< Eq. 8-9: circular segment area / circle area
  double p_all = 0;        ///< Eq. 11: planes * p_cut
  double p3 = 0;           ///< Eq. 12: probability that the cut regions do not overlap
  double coefficient = 0;  ///< Eq. 13 factor (0.8 in the paper)
  double p_corrected = 0;  ///< Eq. 13: coefficient * p_all, the removed volume fraction used
};

/// Evaluates Eq. 5-13 for a mean cutting ratio and a plane count.
PaperEstimate paper_estimate(double mean_zeta, int planes, double coefficient = 0.8);

/// Volume fraction of a ball removed by one plane at distance R (1 - zeta)
/// from the centre: zeta^2 (3 - zeta) / 4 (the 3D counterpart of p_cut).
double cap_volume_fraction(double zeta);

}  // namespace polydem
