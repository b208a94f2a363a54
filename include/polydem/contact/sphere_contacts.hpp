#pragma once
// Contacts involving spheres (clump members): exact closed forms.
#include "polydem/contact/support.hpp"

namespace polydem {

struct SphereContact {
  /// Signed distance between the surfaces [m]: > 0 gap, < 0 minus the penetration depth.
  double distance = 0.0;
  Vec3 normal = Vec3::UnitX();  ///< unit, world, from the first body to the second
  Vec3 point_a = Vec3::Zero();  ///< on the first body's surface (world)
  Vec3 point_b = Vec3::Zero();  ///< on the second body's surface (world)
};

/// Sphere (ca, ra) against sphere (cb, rb). Coincident centres get normal +x.
/// Inline: the sphere pairs of a packing call it once per pair and step.
inline SphereContact sphere_sphere(const Vec3& ca, double ra, const Vec3& cb, double rb) {
  SphereContact c;
  const Vec3 d = cb - ca;
  const double len = d.norm();
  c.normal = len > 0 ? Vec3(d * (1 / len)) : Vec3::UnitX();
  c.distance = len - ra - rb;
  c.point_a = ca + ra * c.normal;
  c.point_b = cb - rb * c.normal;
  return c;
}

/// Sphere (centre, radius) against the half-space {n . x <= offset} of `wall`
/// (wall.normal points out of the wall). Normal from the sphere into the wall (-n).
SphereContact sphere_plane(const Vec3& centre, double radius, const Plane& wall);

/// Polyhedron A against sphere B. Outside: the exact closest point of the
/// polyhedron to the centre (face, edge or vertex). Inside: the nearest face
/// plane (the exact distance from an interior point to the boundary).
/// O(faces * face size), no heap allocation.
SphereContact polyhedron_sphere(const ConvexShape& a, const Pose& pose_a, const Vec3& centre, double radius);

}  // namespace polydem
