#pragma once
// Contact manifold for face-face and edge-face contacts of two polyhedra.
//
// From a penetrating ConvexContact (its normal), the reference face is A's face
// most aligned with the contact normal when it is within the alignment
// threshold, else B's most aligned with -normal (the rule does not flip between
// two level faces as the poses round); the incident face is the other body's
// most anti-aligned face. The incident face is clipped against the reference face's
// side planes (Sutherland-Hodgman) and the points below the reference plane are
// kept: all of them (in the workspace) for the normal
// law, and at most four of them that span the largest area and include the
// deepest (ContactManifold::points) for the tangential history. A flat face
// resting on another thus gets its corner points and their individual depths
// (the right torque). Other contacts (vertex or edge-edge) get the single
// witness point.
#include <cstdint>

#include "polydem/contact/contact_cache.hpp"
#include "polydem/contact/contact_workspace.hpp"
#include "polydem/contact/convex_contact.hpp"
#include "polydem/contact/manifold_point.hpp"

namespace polydem {


struct ContactManifold {
  static constexpr int kMaxPoints = 4;
  ManifoldPoint points[kMaxPoints];
  int count = 0;
  /// Every kept point, before the reduction (count <= kept): they are in
  /// ContactWorkspace::manifold_points of the call's workspace until its next
  /// use (the single witness point alone for an unclipped manifold). An
  /// energy of all of them is continuous where the four change.
  int kept = 0;
  Vec3 normal = Vec3::UnitX();   ///< world, unit, from A to B (the contact's normal)
  /// The reference face's normal, world, unit, from A to B (clipped
  /// manifolds; else the contact's normal): the points' common direction of
  /// the dashpot and the tangent plane.
  Vec3 reference_normal = Vec3::UnitX();
  bool clipped = false;          ///< points from face clipping (else the single witness point)
  bool reference_on_a = true;
  std::uint32_t reference_face = 0, incident_face = 0;
};

struct ManifoldSettings {
  /// A face is used as reference when cos(angle to the normal) >= this.
  double face_alignment = 0.9998;  // about 1.1 degrees
  /// With a cache whose last manifold was clipped, faces stay in use down to
  /// this alignment (hysteresis: a contact rocking about the threshold does
  /// not switch between the single point and the clip at every swing). The
  /// default, equal to face_alignment, has none; World uses cos 2.2 degrees.
  double face_alignment_keep = 0.9998;
  /// With a cache whose last manifold was clipped, the faces that clip used
  /// stay in use while each is within this angle [rad] of the best aligned
  /// face of its body (hysteresis: a normal that wanders about the bisector
  /// of two faces does not switch the clip's faces, and with them its whole
  /// point set, at every swing). 0, the default: none. World uses 1 degree.
  double face_keep_angle = 0.0;
  /// Clipped points up to this far above the reference plane are kept [m]
  /// (with their negative depth), for speculative contacts.
  double margin = 0.0;
  /// A contact is held (persistent_manifold.hpp) while no point of either
  /// body has moved relative to the other by more than this fraction of the
  /// contact's depth at its last query: its depths then come from the held
  /// features without a narrowphase query or a clip. What a hold misses (a
  /// deeper corner or vertex taking over) is one-sided, a softer contact, so
  /// the bound is on the depth, whose error it is. 0, the default: every step
  /// queries and clips (the exact path). Read by the time-stepping loop.
  double hold_fraction = 0.0;
};

/// Manifold of a contact found by collide() for the same shapes and poses.
/// Scratch in ws (ws.polygon, ws.depth); no heap allocation once ws has grown
/// to the largest face.
ContactManifold contact_manifold(const ConvexShape& a, const Pose& pose_a, const ConvexShape& b, const Pose& pose_b,
                                 const ConvexContact& contact, ContactWorkspace& ws,
                                 const ManifoldSettings& settings = {});

/// The same manifold (bit for bit), faster for a persistent contact: `cache`
/// is the pair's ContactCache (the one given to collide()); its manifold face
/// hints are read and updated. A hinted face is taken only when the direction
/// lies in its certified normal cone (ConvexShape::normal_radius), otherwise
/// all faces are scanned, so any hint gives the same answer. The one state
/// the cache carries is ContactCache::manifold_clipped: while it is set the
/// threshold is settings.face_alignment_keep (the same answer as the call
/// without cache when that equals face_alignment, the default).
ContactManifold contact_manifold(const ConvexShape& a, const Pose& pose_a, const ConvexShape& b, const Pose& pose_b,
                                 const ConvexContact& contact, ContactCache& cache, ContactWorkspace& ws,
                                 const ManifoldSettings& settings = {});

}  // namespace polydem
