#pragma once
// A clipped manifold held between steps, after Bullet's persistent manifold:
// while the two bodies have moved little relative to each other since the
// clip, each step's points come from the poses in O(points) instead of a
// narrowphase query and a new clip.
//
// What is held is the clip's topology, not its positions. Each clipped point
// is the intersection of three planes (manifold_point.hpp): the incident
// face's, and the two of its feature id's labels, each an incident edge's
// plane (fixed in the incident body) or a reference side's (fixed in the
// reference body). The held manifold keeps those planes in their bodies'
// frames, with the reference face's plane, and intersects them again at the
// new poses: a held point is then the point the clip would give at those poses
// for as long as the clip's topology (its faces, the four points' features)
// is the same, to rounding, with the same depth gradient
// (ManifoldPoint::direction). What holding misses is a change of that
// topology: a corner entering or leaving the reference face, another four
// kept, other faces. The tolerance bounds how late such a change is seen.
//
// The motion bound: a point of B within `reach_b` of B's centre has moved
// relative to A by at most ||R_rel - R_rel,0||_F reach_b + |x_rel - x_rel,0|
// (R_rel, x_rel: B's pose in A's frame now and at the clip), and the held
// manifold is used while that is at most the tolerance.
#include <cstdint>

#include "polydem/contact/manifold.hpp"
#include "polydem/geometry/convex_shape.hpp"
#include "polydem/geometry/pose.hpp"

namespace polydem {

struct PersistentManifold {
  static constexpr int kMaxPoints = ContactManifold::kMaxPoints;
  Mat3 rel_rotation = Mat3::Identity();  ///< B's rotation in A's frame at the clip
  Vec3 rel_position = Vec3::Zero();      ///< B's centre in A's frame at the clip [m]
  Plane reference;                       ///< the reference face, reference body's frame (outward unit normal)
  Plane incident;                        ///< the incident face, incident body's frame
  /// Each point's two label planes, each in its own body's frame.
  Plane first[kMaxPoints], second[kMaxPoints];
  std::uint64_t feature[kMaxPoints] = {};
  double scale_a = 0, scale_b = 0;       ///< the bodies' scales at the clip (a grown body is clipped again)
  double tolerance = 0;                  ///< the motion bound it is held within [m]
  std::uint32_t reference_face = 0, incident_face = 0;
  /// The incident body's deepest vertex below the reference plane at the
  /// last update (hill-climbing hint, incident body's shape).
  std::uint32_t deepest_hint = 0;
  /// Bit k: point k's first plane is on the incident body; bit 4 + k: its second.
  std::uint8_t on_incident = 0;
  std::uint8_t count = 0;                ///< 0: nothing held
  bool reference_on_a = true;
  /// A single-point contact is held (count 1, no planes): its depth comes
  /// from the pair's cached feature (feature_contact(), convex_contact.hpp).
  bool single = false;

  void clear() { count = 0, single = false; }
};

/// Holds the clipped manifold `m` that contact_manifold() gave for shapes a,
/// b at poses pa, pb (its ContactManifold::points), with the bodies' scales
/// and the motion bound `tolerance` [m] it is to be held within.
/// A's planes are kept in `frame_a`, the frame they move with (pa for a body;
/// a wall's own frame for the box solid cut around a body). The held points
/// are checked against the clip's (position and depth within 1e-9 of the
/// shapes' size); an unclipped manifold, one without points or one whose
/// points the planes do not give back clears `held`. Returns whether
/// something is held.
bool hold_manifold(const ContactManifold& m, const ConvexShape& a, const Pose& pa, const ConvexShape& b,
                   const Pose& pb, const Pose& frame_a, double scale_a, double scale_b, double tolerance,
                   PersistentManifold& held);

/// Holds a single-point contact whose cached feature collide() has just
/// certified: the motion bound's reference (B's pose in `frame_a`) and the
/// scales, and the motion bound `tolerance` [m] it is held within. Later
/// steps take the feature's depth (feature_contact()) instead of a query
/// while single_held_within() allows.
void hold_single(const Pose& frame_a, const Pose& pb, double scale_a, double scale_b, double tolerance,
                 PersistentManifold& held);

/// True when `held` holds a single point, the scales are the hold's and the
/// motion bound is within the hold's tolerance for B's points within `reach_b`.
bool single_held_within(const PersistentManifold& held, const Pose& frame_a, const Pose& pb, double scale_a,
                        double scale_b, double reach_b);

/// The held manifold with A's frame at `frame_a` and B at pb: true, with
/// `out` filled (count, each point's world position, depth [m, > 0
/// penetrating], direction and feature id, the reference normal, clipped,
/// faces; kept = count), when a clip is held, the scales are those of the
/// clip, the motion bound above is within the hold's tolerance for B's
/// points within `reach_b` [m] of its centre and, given the incident body's
/// shape `incident`, no vertex of it is deeper below the reference plane
/// than the deepest held point (a corner the hold does not track would take
/// over; its support is found by hill climbing from held.deepest_hint,
/// stored back). False (and `out` untouched) otherwise: the caller clips again.
bool update_held_manifold(PersistentManifold& held, const ConvexShape* incident, const Pose& frame_a, const Pose& pb,
                          double scale_a, double scale_b, double reach_b, ContactManifold& out);

}  // namespace polydem
