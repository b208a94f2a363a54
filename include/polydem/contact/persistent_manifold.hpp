#pragma once
// A clipped manifold held between steps, after Bullet's persistent manifold:
// its points are kept in the incident body's frame and the reference face's
// plane in the reference body's frame, and while the two bodies have moved
// little relative to each other since the clip, each step's depths come from
// the poses in O(points) instead of a narrowphase query and a new clip.
//
// What a held point means: the material point of the incident body where the
// clip put it, below the reference plane, which moves with the reference
// body. Its depth d = offset - n . p is a smooth function of the two poses
// whose gradient with respect to a rigid motion of B is the reference normal
// at p (ManifoldPoint::direction = the reference normal, from A to B), so a
// normal law of the held depths is an exact potential while the manifold is
// held. The clip's own points differ from the held ones in two ways, both
// bounded by the relative motion since the clip: a point where an incident
// edge crosses a reference side slides along the edge (the held point stays
// on the body), and points that would enter or leave the clip are not seen
// until the next clip. An incident vertex inside the reference face is the
// same point either way, to rounding.
//
// The motion bound: a point of B within `reach_b` of B's centre has moved
// relative to A by at most ||R_rel - R_rel,0||_F reach_b + |x_rel - x_rel,0|
// (R_rel, x_rel: B's pose in A's frame now and at the clip), and the held
// manifold is used while that is at most the tolerance.
#include <cstdint>

#include "polydem/contact/manifold.hpp"
#include "polydem/geometry/pose.hpp"

namespace polydem {

struct PersistentManifold {
  static constexpr int kMaxPoints = ContactManifold::kMaxPoints;
  Mat3 rel_rotation = Mat3::Identity();  ///< B's rotation in A's frame at the clip
  Vec3 rel_position = Vec3::Zero();      ///< B's centre in A's frame at the clip [m]
  Vec3 plane_normal = Vec3::UnitZ();     ///< reference face's outward unit normal, reference body's frame
  double plane_offset = 0;               ///< plane_normal . x of the reference face, reference body's frame [m]
  Vec3 local[kMaxPoints];                ///< the points, incident body's frame [m]
  std::uint64_t feature[kMaxPoints] = {};
  double scale_a = 0, scale_b = 0;       ///< the bodies' scales at the clip (a grown body is clipped again)
  std::uint32_t reference_face = 0, incident_face = 0;
  std::uint8_t count = 0;                ///< 0: nothing held
  bool reference_on_a = true;

  void clear() { count = 0; }
};

/// Holds the clipped manifold `m` of the bodies at poses pa, pb (the ones
/// contact_manifold() was given) with their scales: its ContactManifold::points.
/// An unclipped manifold or one without points clears `held`; returns whether
/// something is held.
bool hold_manifold(const ContactManifold& m, const Pose& pa, const Pose& pb, double scale_a, double scale_b,
                   PersistentManifold& held);

/// The held manifold at poses pa, pb: true, with `out` filled (count, each
/// point's world position, depth [m, > 0 penetrating] and direction, the
/// reference normal, clipped, faces, feature ids; kept = count), when the
/// scales are those of the clip and the motion bound above is within
/// `tolerance` [m] for points within `reach_b` [m] of B's centre. False
/// (and `out` untouched) otherwise: the caller clips again.
bool update_held_manifold(const PersistentManifold& held, const Pose& pa, const Pose& pb, double scale_a,
                          double scale_b, double tolerance, double reach_b, ContactManifold& out);

}  // namespace polydem
