#pragma once
// The broadphase's per-step input: tight world-frame bounds of every body,
// viewed (not owned) as structure of arrays straight from the DEM state.
#include <cstddef>
#include <span>
#include <stdexcept>

#include "polydem/geometry/types.hpp"

namespace polydem {

class BodyBounds {
 public:
  /// Bounding spheres: body i is the box centres[i] +- radii[i] [m], world
  /// frame. With the body's reference point at its centroid and radius =
  /// ConvexShape::bounding_radius this box does not change under rotation.
  static BodyBounds spheres(std::span<const Vec3> centres, std::span<const double> radii) {
    if (centres.size() != radii.size()) throw std::invalid_argument("BodyBounds::spheres: size mismatch");
    return BodyBounds(centres, {}, radii, true);
  }
  /// Axis-aligned boxes [lower[i], upper[i]] [m], world frame, lower <= upper.
  static BodyBounds boxes(std::span<const Vec3> lower, std::span<const Vec3> upper) {
    if (lower.size() != upper.size()) throw std::invalid_argument("BodyBounds::boxes: size mismatch");
    return BodyBounds(lower, upper, {}, false);
  }

  std::size_t size() const { return first_.size(); }

  /// Tight box of body i.
  void get(std::size_t i, Vec3& lower, Vec3& upper) const {
    if (is_spheres_) {
      const Vec3 r = Vec3::Constant(radii_[i]);
      lower = first_[i] - r;
      upper = first_[i] + r;
    } else {
      lower = first_[i];
      upper = second_[i];
    }
  }

 private:
  BodyBounds(std::span<const Vec3> first, std::span<const Vec3> second, std::span<const double> radii,
             bool is_spheres)
      : first_(first), second_(second), radii_(radii), is_spheres_(is_spheres) {}
  std::span<const Vec3> first_;
  std::span<const Vec3> second_;
  std::span<const double> radii_;
  bool is_spheres_ = false;
};

}  // namespace polydem
