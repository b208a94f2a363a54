#include "polydem/contact/sphere_contacts.hpp"

#include <algorithm>
#include <cmath>

#include "face_scan.hpp"

namespace polydem {

SphereContact sphere_plane(const Vec3& centre, double radius, const Plane& wall) {
  SphereContact c;
  c.normal = -wall.normal;
  const double h = wall.signed_distance(centre);  // centre height above the wall
  c.distance = h - radius;
  c.point_a = centre - radius * wall.normal;
  c.point_b = centre - h * wall.normal;
  return c;
}

SphereContact polyhedron_sphere(const ConvexShape& a, const Pose& pose_a, const Vec3& centre, double radius) {
  SphereContact c;
  const Vec3 p = pose_a.to_body(centre);
  // Inside test and nearest face plane.
  const detail::FaceExtreme nearest = detail::farthest_face_plane(a, p);
  const double max_s = nearest.value;
  const std::size_t max_f = nearest.face;
  Vec3 closest, n;
  double dist;
  if (max_s <= 0) {  // inside: the nearest face plane
    n = a.face_planes[max_f].normal;
    closest = p - max_s * n;
    dist = max_s;  // <= 0
  } else {
    // Outside: closest point over the faces that face the centre.
    double best = INFINITY;
    closest = p;
    for (std::size_t f = 0; f < a.face_count(); ++f) {
      const Plane& pl = a.face_planes[f];
      const double s = pl.signed_distance(p);
      if (s <= 0) continue;
      const auto fv = a.face(f);
      const Vec3 q = p - s * pl.normal;  // projection onto the plane
      bool inside = true;
      for (std::size_t i = 0; i < fv.size() && inside; ++i) {
        const Vec3& v0 = a.vertices[fv[i]];
        const Vec3& v1 = a.vertices[fv[i + 1 == fv.size() ? 0 : i + 1]];
        inside = (v1 - v0).cross(q - v0).dot(pl.normal) >= 0;
      }
      if (inside) {
        if (s * s < best) best = s * s, closest = q;
        continue;
      }
      for (std::size_t i = 0; i < fv.size(); ++i) {
        const Vec3& v0 = a.vertices[fv[i]];
        const Vec3& v1 = a.vertices[fv[i + 1 == fv.size() ? 0 : i + 1]];
        const Vec3 e = v1 - v0;
        const double t = std::clamp((p - v0).dot(e) / e.squaredNorm(), 0.0, 1.0);
        const Vec3 x = v0 + t * e;
        const double d2 = (p - x).squaredNorm();
        if (d2 < best) best = d2, closest = x;
      }
    }
    dist = std::sqrt(best);
    n = dist > 0 ? Vec3((p - closest) / dist) : Vec3(a.face_planes[max_f].normal);
  }
  c.normal = pose_a.direction_to_world(n);
  c.distance = dist - radius;
  c.point_a = pose_a.to_world(closest);
  c.point_b = centre - radius * c.normal;
  return c;
}

}  // namespace polydem
