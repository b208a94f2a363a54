#pragma once
// Axis-aligned boxes for the broadphase. Bodies give tight world-frame boxes
// in double precision; the broadphase stores them inflated and rounded
// outward to float, which is what Embree's BVH works with. The rounding is
// exact-safe: the float box always contains the double box it came from.
#include <array>
#include <cmath>
#include <limits>

#include "polydem/geometry/types.hpp"

namespace polydem {

/// World-frame axis-aligned box in single precision [m]. Boxes are closed:
/// two boxes that only touch overlap.
struct FloatBox {
  std::array<float, 3> lower{};
  std::array<float, 3> upper{};
};

/// Largest float <= x. x must be finite and within the float range.
inline float round_down_to_float(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}

/// Smallest float >= x. x must be finite and within the float range.
inline float round_up_to_float(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

/// Bodies farther than this from the origin [m] are rejected by the broadphase
/// (the float conversion must stay finite).
inline constexpr double max_broadphase_coordinate = 1e30;

/// [lower - margin, upper + margin] rounded outward to float. margin >= 0 [m].
/// The result contains the double box [lower, upper] exactly (no tolerance).
inline FloatBox inflate_to_float(const Vec3& lower, const Vec3& upper, double margin) {
  FloatBox b;
  for (int k = 0; k < 3; ++k) {
    b.lower[k] = round_down_to_float(lower[k] - margin);
    b.upper[k] = round_up_to_float(upper[k] + margin);
  }
  return b;
}

/// Closed-interval overlap on all three axes (touching counts as overlap).
inline bool overlaps(const FloatBox& a, const FloatBox& b) {
  return a.lower[0] <= b.upper[0] && b.lower[0] <= a.upper[0] &&  //
         a.lower[1] <= b.upper[1] && b.lower[1] <= a.upper[1] &&  //
         a.lower[2] <= b.upper[2] && b.lower[2] <= a.upper[2];
}

/// True when the double box [lower, upper] lies inside `box` (exact comparison).
inline bool contains(const FloatBox& box, const Vec3& lower, const Vec3& upper) {
  for (int k = 0; k < 3; ++k)
    if (!(static_cast<double>(box.lower[k]) <= lower[k] && upper[k] <= static_cast<double>(box.upper[k])))
      return false;
  return true;
}

/// Closed-interval overlap of two double boxes (touching counts as overlap).
inline bool overlaps(const Vec3& lower_a, const Vec3& upper_a, const Vec3& lower_b, const Vec3& upper_b) {
  for (int k = 0; k < 3; ++k)
    if (!(lower_a[k] <= upper_b[k] && lower_b[k] <= upper_a[k])) return false;
  return true;
}

}  // namespace polydem
