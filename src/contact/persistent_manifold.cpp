// Held manifolds (persistent_manifold.hpp): the points in the incident body's
// frame, the reference plane in the reference body's, and the motion bound.
#include "polydem/contact/persistent_manifold.hpp"

#include <cmath>

namespace polydem {

bool hold_manifold(const ContactManifold& m, const Pose& pa, const Pose& pb, double scale_a, double scale_b,
                   PersistentManifold& held) {
  if (!m.clipped || m.count <= 0) {
    held.clear();
    return false;
  }
  const Pose& ref = m.reference_on_a ? pa : pb;
  const Pose& inc = m.reference_on_a ? pb : pa;
  const double sign_b = m.reference_on_a ? 1.0 : -1.0;  // reference_normal points from A to B
  const Pose rel = relative_pose(pa, pb);
  held.rel_rotation = rel.rotation;
  held.rel_position = rel.position;
  held.plane_normal = sign_b * ref.direction_to_body(m.reference_normal);
  // every point lies at its depth below the plane: the offset from their mean
  double offset = 0;
  for (int k = 0; k < m.count; ++k) {
    const ManifoldPoint& p = m.points[k];
    offset += p.depth + held.plane_normal.dot(ref.to_body(p.position));
    held.local[k] = inc.to_body(p.position);
    held.feature[k] = p.feature;
  }
  held.plane_offset = offset / m.count;
  held.scale_a = scale_a, held.scale_b = scale_b;
  held.reference_face = m.reference_face, held.incident_face = m.incident_face;
  held.reference_on_a = m.reference_on_a;
  held.count = static_cast<std::uint8_t>(m.count);
  return true;
}

bool update_held_manifold(const PersistentManifold& held, const Pose& pa, const Pose& pb, double scale_a,
                          double scale_b, double tolerance, double reach_b, ContactManifold& out) {
  if (held.count == 0 || scale_a != held.scale_a || scale_b != held.scale_b) return false;
  const Mat3 at = pa.rotation.transpose();
  const Mat3 rr = at * pb.rotation;
  const Vec3 xr = at * (pb.position - pa.position);
  const double motion = (rr - held.rel_rotation).norm() * reach_b + (xr - held.rel_position).norm();
  if (!(motion <= tolerance)) return false;
  const Pose& ref = held.reference_on_a ? pa : pb;
  const Pose& inc = held.reference_on_a ? pb : pa;
  const double sign_b = held.reference_on_a ? 1.0 : -1.0;
  const Vec3 n = ref.direction_to_world(held.plane_normal);  // outward of the reference body
  const double offset = held.plane_offset + n.dot(ref.position);
  const Vec3 normal = sign_b * n;
  out.count = out.kept = held.count;
  for (int k = 0; k < held.count; ++k) {
    ManifoldPoint& p = out.points[k];
    p.position = inc.to_world(held.local[k]);
    p.depth = offset - n.dot(p.position);
    p.direction = normal;
    p.feature = held.feature[k];
  }
  out.normal = out.reference_normal = normal;
  out.clipped = true;
  out.reference_on_a = held.reference_on_a;
  out.reference_face = held.reference_face, out.incident_face = held.incident_face;
  return true;
}

}  // namespace polydem
