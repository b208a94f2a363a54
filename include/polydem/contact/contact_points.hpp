#pragma once
// Contact points per pair of shape kinds, from one table (after Box2D v3's
// manifold functions registered by shape type). Every function of the table
// fills the same record, ContactPoints: the points a law acts at, each with
// its position, normal, depth gradient, depth and feature id. The dynamics
// applies one law to that record and does no geometry.
//
// | pair                         | function                 | points                                  |
// |------------------------------|--------------------------|-----------------------------------------|
// | sphere or clump x the same   | spheres x spheres        | one per touching member pair            |
// | polyhedron x sphere or clump | polyhedron x spheres     | one per touching member (closest point) |
// | polyhedron x polyhedron      | by PointGeometry         | witness, clipped manifold or overlap    |
// | wall solid x sphere or clump | wall x spheres           | one per touching member (closest point) |
// | wall solid x polyhedron      | by PointGeometry         | as body pairs; a plane by its vertices  |
//
// Sphere and clump points are independent springs; with more touching members
// than four, the deepest four are kept (one rule for every kind). A
// polyhedron's manifold points share one energy (ContactPoints::shared).
#include <cstdint>
#include <vector>

#include "polydem/contact/contact_cache.hpp"
#include "polydem/contact/contact_workspace.hpp"
#include "polydem/contact/convex_contact.hpp"
#include "polydem/contact/manifold.hpp"
#include "polydem/contact/persistent_manifold.hpp"
#include "polydem/contact/shape_kind.hpp"
#include "polydem/contact/sphere_contacts.hpp"
#include "polydem/contact/volume_law.hpp"
#include "polydem/geometry/convex_shape.hpp"
#include "polydem/geometry/pose.hpp"

namespace polydem {

/// One point a contact law acts at (world frame).
struct ContactPoint {
  Vec3 pos;
  Vec3 n;        ///< contact normal (unit, a to b): dashpot and tangent plane
  Vec3 dir;      ///< depth gradient (ManifoldPoint::direction): the elastic force on b is elastic * dir
  double depth;  ///< this point's depth [m] (> 0: penetrating)
  double elastic = 0;  ///< elastic force magnitude [N] (set by the law)
  double weight = 1;   ///< share of the contact's dashpot (set by the law)
  std::uint64_t feature;  ///< finds the point again next step (kSingleFeature: a witness point)
};

/// The exponent q of the manifold law's shared energy of its point depths,
/// E = 1/2 kn (sum d_i^q)^(2/q) (dynamics/contact_forces.cpp; the clip's
/// energy depth in take_manifold, contact_points.cpp, uses the same q).
inline constexpr double kManifoldEnergyExponent = 8;

/// What a polyhedron pair's law asks of its geometry.
enum class PointGeometry : std::uint8_t {
  witness,   ///< the point law: one point between the narrowphase's witness points
  manifold,  ///< the manifold law: the clipped face pair (or the witness point)
  overlap,   ///< the volume law: the exact overlap's line of action
};

/// A body as the table's functions see it: world pose, scaled.
struct ContactSide {
  ShapeKind kind = ShapeKind::sphere;
  const Vec3* centre = nullptr;    ///< world [m]
  const Mat3* rotation = nullptr;  ///< body to world
  double radius = 0;               ///< bounding radius [m] (a sphere's radius)
  double scale = 1;
  const ConvexShape* shape = nullptr;    ///< polyhedron, scaled
  const ClumpMember* members = nullptr;  ///< clump, unscaled (times `scale`)
  std::uint32_t member_count = 0;
  double max_face_area = 0;   ///< polyhedron's largest face, scaled [m^2] (volume law)
  double contact_radius = 0;  ///< polyhedron's contact radius, scaled [m] (volume law)
};

/// A wall as a convex solid. A rectangle is the box [-half_u, half_u] x
/// [-half_v, half_v] x [-thickness, 0] in the frame (u, v, n) at `centre`
/// (its face at n = 0, its body behind); a plane is the half-space n . x <=
/// n . centre.
struct WallSolid {
  Vec3 centre = Vec3::Zero();
  Vec3 n = Vec3::UnitZ();  ///< unit, out of the solid into the free space
  Vec3 u = Vec3::UnitX(), v = Vec3::UnitY();
  double half_u = 0, half_v = 0;
  double thickness = 0;  ///< [m]; 0: four times the bounding radius of the body it meets
  bool rectangle = false;
};

/// How the volume law is calibrated for a pair (pair_volume_law()).
struct VolumeLawChoice {
  double kn = 0;               ///< the stiffness it matches [N/m]
  double exponent = 2;         ///< of E = c V^p / p
  double reference_area = 0;   ///< > 0: a flat face of this area [m^2]
  double reference_depth = 0;  ///< > 0 [m]; 0: 1 % of the smaller bounding radius
  bool sphere_pair = false;    ///< calibrated on the pair's equivalent spheres (else the smaller largest face)
};

/// The pair's volume law: with a reference area, a flat face of that area
/// (VolumeLaw::matching); else the equivalent sphere pair of the contact radii
/// rc1, rc2 (rc2 = infinity for a wall), or the smaller largest face
/// `area_ref`, at the reference depth (default 1 % of r_min).
VolumeLaw pair_volume_law(const VolumeLawChoice& choice, double area_ref, double rc1, double rc2, double r_min);

/// The query's settings, the pair's memory and the thread's scratch.
struct ContactQuery {
  PointGeometry geometry = PointGeometry::manifold;
  const NarrowphaseSettings* narrowphase = nullptr;
  const ManifoldSettings* manifold = nullptr;
  VolumeLawChoice volume;  ///< geometry == overlap
  ContactCache* cache = nullptr;       ///< the pair's narrowphase memory
  /// The pair's held manifold (null: holding off; ManifoldSettings::hold_fraction > 0 with one).
  PersistentManifold* hold = nullptr;
  ContactWorkspace* workspace = nullptr;
  std::vector<ContactPoint>* all_points = nullptr;  ///< room for ContactPoints::all
  ConvexShape* wall_box = nullptr;  ///< wall queries: a wall_box_shape(), resized per query
};

/// The cube [-1, 1]^3 with faces -x, +x, -y, +y, -z, +z in that order: the
/// topology a rectangle's box solid is cut from (ContactQuery::wall_box).
ConvexShape wall_box_shape();

/// The points of one contact.
struct ContactPoints {
  static constexpr int kMaxPoints = 4;
  /// The points with tangential history: at most four (the deepest kept).
  ContactPoint point[kMaxPoints];
  int count = 0;
  /// The normal law's points where they are more than `point` (a face against
  /// a wall: every vertex below it), in ContactQuery::all_points; null: `point`.
  ContactPoint* all = nullptr;
  int all_count = 0;
  double depth = 0;     ///< the contact's depth [m]
  bool shared = false;  ///< the points share one energy (a polyhedron's manifold), else independent springs
  bool queried = false, from_cache = false, from_hold = false;  ///< narrowphase work this step
  /// Volume law (geometry == overlap): the stored energy E(V) [J] (< 0: not the
  /// volume law), the flat-contact stiffness (p - 1) c V^(p-2) |S|^2 (or the
  /// secant |F| / depth for p = 1) [N/m], and the pure couple on b [N m].
  double volume_energy = -1;
  double volume_stiffness = 0;
  Vec3 couple = Vec3::Zero();

  /// Adds `c`, keeping the deepest kMaxPoints (the first of equal depths).
  void add_deepest(const ContactPoint& c);
};

/// The contact of bodies a and b (the table's function for their kinds);
/// `out` starts empty. A polyhedron pair's points follow q.geometry.
void pair_contact_points(const ContactSide& a, const ContactSide& b, ContactQuery& q, ContactPoints& out);
/// The contact of wall solid w (side a, its normal into the free space) with body b.
void wall_contact_points(const WallSolid& w, const ContactSide& b, ContactQuery& q, ContactPoints& out);
/// The point that wall_contact_points gives a lone sphere (centre c, radius r
/// [m]): the closest point of w's solid, or out through its nearest face from
/// inside; feature 0, weight 1. False where they do not touch.
bool sphere_wall_point(const WallSolid& w, const Vec3& c, double r, ContactPoint& p);
/// A sphere contact's one point: midway between the two surface points, the
/// contact's normal, depth -distance, weight 1, the given feature. False
/// where they do not touch.
inline bool sphere_point(const SphereContact& sc, std::uint64_t feature, ContactPoint& p) {
  if (sc.distance >= 0) return false;
  p = {0.5 * (sc.point_a + sc.point_b), sc.normal, sc.normal, -sc.distance, 0, 1, feature};
  return true;
}
/// The point that the table gives a pair of spheres (centres ca, cb, radii
/// ra, rb [m]; a clump's members pair by pair): sphere_point of
/// sphere_sphere, normal from a to b. Inline: the direct sphere path of the
/// dynamics calls it per pair and step.
inline bool sphere_sphere_point(const Vec3& ca, double ra, const Vec3& cb, double rb, std::uint64_t feature,
                                ContactPoint& p) {
  return sphere_point(sphere_sphere(ca, ra, cb, rb), feature, p);
}

}  // namespace polydem
