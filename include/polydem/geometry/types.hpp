#pragma once
// Basic floating-point geometry types shared by every subsystem.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace polydem {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// Oriented plane {x : normal . x = offset}. `normal` is a unit vector pointing
/// out of the half-space the plane bounds (the kept side is normal . x <= offset).
struct Plane {
  Vec3 normal = Vec3::UnitZ();
  double offset = 0.0;

  double signed_distance(const Vec3& x) const { return normal.dot(x) - offset; }
};

}  // namespace polydem
