#pragma once
// What a body is: its kind (how it moves) and its shape (what it touches
// with: ShapeKind, contact/shape_kind.hpp).
#include <cstdint>
#include <vector>

#include "polydem/contact/shape_kind.hpp"
#include "polydem/geometry/types.hpp"

namespace polydem {

enum class BodyKind : std::uint8_t {
  free,            ///< moved by forces (contacts, gravity, damping)
  fixed,           ///< never moves; takes contact forces
  velocity_driven, ///< moves with its prescribed velocity and angular velocity; forces are recorded only
  force_driven,    ///< free, plus a prescribed external force and torque (set_applied_load)
};

/// Mass properties of a body in its principal frame (centroid at the origin).
struct BodyMass {
  double mass = 0;                     ///< [kg]
  Vec3 inertia = Vec3::Zero();         ///< principal moments [kg m^2]
};

}  // namespace polydem
