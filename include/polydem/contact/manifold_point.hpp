#pragma once
// One point of a contact manifold (contact_manifold(), manifold.hpp).
#include <cstdint>

#include "polydem/geometry/types.hpp"

namespace polydem {

/// A manifold point's depth is a function of the two poses. `direction` is
/// its exact gradient with respect to a rigid motion of B (A held): moving B
/// by a small rigid motion du(x) changes the depth by -direction . du(position)
/// (to first order), so a normal force F along `direction` at `position` on B
/// (and its opposite on A) is the gradient of any energy E(depths) with
/// F = dE/d depth, while the point's features stay the same.
///
/// Where it comes from (the point is the intersection of three planes, each
/// fixed in one body): an incident vertex has direction = the reference
/// normal; a crossing of an incident edge with a side plane of the reference
/// face has n - (n . e) / (s . e) s (e the edge, s the side's normal); a
/// corner of the reference face inside the incident face has m / (m . n)
/// (m the incident face's normal). It differs from the contact normal by
/// O(tilt) on nearly parallel faces.
struct ManifoldPoint {
  Vec3 position = Vec3::Zero();  ///< world [m]: on the incident face
  double depth = 0.0;            ///< [m] below the reference face along its normal (> 0: penetrating)
  Vec3 direction = Vec3::UnitX();  ///< world; see above (unit for vertex points and single points)
  /// Which features make the point (Box2D-style feature id): the reference
  /// side (A or B), the reference and incident faces and the two clip planes
  /// through the point (incident edges or reference sides). The same id on the
  /// next step means the same geometric point; kSingleFeature: the witness point.
  std::uint64_t feature = 0;
};
inline constexpr std::uint64_t kSingleFeature = ~std::uint64_t{0};

/// A clipped point's feature id ends in its two plane labels, (first << 16) |
/// second, each 16 bits: an incident edge k (the plane through the incident
/// face's corners k and k + 1 normal to that face), or a reference side i
/// (kClipSideLabel | i: the plane through the reference face's corners i and
/// i + 1 normal to that face). Both edges: an incident vertex; both sides: a
/// reference corner; one of each: an incident edge crossing a side.
inline constexpr std::uint32_t kClipSideLabel = 0x8000u;

}  // namespace polydem
