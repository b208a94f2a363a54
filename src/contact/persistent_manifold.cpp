// Held manifolds (persistent_manifold.hpp): each point as the intersection of
// the incident face's plane with its two label planes, each kept in its own
// body's frame, and the motion bound.
#include "polydem/contact/persistent_manifold.hpp"

#include <algorithm>
#include <cmath>

namespace polydem {
namespace {

Plane to_world(const Plane& p, const Pose& frame) {
  const Vec3 n = frame.direction_to_world(p.normal);
  return {n, p.offset + n.dot(frame.position)};
}
Plane to_frame(const Plane& p, const Pose& frame) {
  const Vec3 n = frame.direction_to_body(p.normal);
  return {n, p.offset - p.normal.dot(frame.position)};
}

/// The plane of label `label` in its shape's frame (manifold_point.hpp): an
/// incident edge of face `inc_face` of `inc`, or a side of face `ref_face`
/// of `ref`. `on_incident` tells which.
Plane label_plane(std::uint32_t label, const ConvexShape& ref, std::uint32_t ref_face, const ConvexShape& inc,
                  std::uint32_t inc_face, bool& on_incident) {
  on_incident = (label & kClipSideLabel) == 0;
  const ConvexShape& s = on_incident ? inc : ref;
  const std::uint32_t f = on_incident ? inc_face : ref_face;
  const auto fv = s.face(f);
  const std::size_t i = label & ~kClipSideLabel;
  const Vec3& v0 = s.vertices[fv[i]];
  const Vec3& v1 = s.vertices[fv[i + 1 == fv.size() ? 0 : i + 1]];
  const Vec3 n = (v1 - v0).cross(s.face_planes[f].normal);
  return {n, n.dot(v0)};
}

/// Point k of the held manifold in world coordinates: the three planes'
/// intersection, its depth below the reference plane `rw` and its depth
/// gradient for a motion of B (manifold_point.hpp). False: the planes are
/// degenerate.
bool held_point(const PersistentManifold& h, int k, const Pose& ref, const Pose& inc, const Plane& rw,
                ManifoldPoint& out) {
  const bool i1 = (h.on_incident >> k) & 1, i2 = (h.on_incident >> (4 + k)) & 1;
  const Plane p0 = to_world(h.incident, inc);
  const Plane p1 = to_world(h.first[k], i1 ? inc : ref);
  const Plane p2 = to_world(h.second[k], i2 ? inc : ref);
  const Vec3 c12 = p1.normal.cross(p2.normal), c20 = p2.normal.cross(p0.normal), c01 = p0.normal.cross(p1.normal);
  const double det = p0.normal.dot(c12);
  if (!(std::abs(det) > 1e-9 * p0.normal.norm() * p1.normal.norm() * p2.normal.norm())) return false;
  out.position = (p0.offset * c12 + p1.offset * c20 + p2.offset * c01) / det;
  out.depth = rw.offset - rw.normal.dot(out.position);
  // a rigid motion du of the incident body changes the depth by -dir . du
  // (the planes on it move; N^T lambda = n, lambda_k = n . c_k / det)
  Vec3 dir = rw.normal;
  if (!(i1 && i2)) {
    dir = (rw.normal.dot(c12) / det) * p0.normal;
    if (i1) dir += (rw.normal.dot(c20) / det) * p1.normal;
    if (i2) dir += (rw.normal.dot(c01) / det) * p2.normal;
  }
  out.direction = h.reference_on_a ? dir : Vec3(-dir);
  out.feature = h.feature[k];
  return true;
}

/// Within the motion bound since the hold (persistent_manifold.hpp), at the hold's scales.
bool within_bound(const PersistentManifold& held, const Pose& frame_a, const Pose& pb, double scale_a, double scale_b,
                  double reach_b) {
  if (held.count == 0 || scale_a != held.scale_a || scale_b != held.scale_b) return false;
  const Mat3 at = frame_a.rotation.transpose();
  const Mat3 rr = at * pb.rotation;
  const Vec3 xr = at * (pb.position - frame_a.position);
  const double motion = (rr - held.rel_rotation).norm() * reach_b + (xr - held.rel_position).norm();
  return motion <= held.tolerance;
}

void hold_reference(const Pose& frame_a, const Pose& pb, double scale_a, double scale_b, double tolerance,
                    PersistentManifold& held) {
  held.tolerance = tolerance;
  const Pose rel = relative_pose(frame_a, pb);
  held.rel_rotation = rel.rotation;
  held.rel_position = rel.position;
  held.scale_a = scale_a, held.scale_b = scale_b;
}

}  // namespace

void hold_single(const Pose& frame_a, const Pose& pb, double scale_a, double scale_b, double tolerance,
                 PersistentManifold& held) {
  held.clear();
  hold_reference(frame_a, pb, scale_a, scale_b, tolerance, held);
  held.single = true;
  held.count = 1;
}

bool single_held_within(const PersistentManifold& held, const Pose& frame_a, const Pose& pb, double scale_a,
                        double scale_b, double reach_b) {
  return held.single && within_bound(held, frame_a, pb, scale_a, scale_b, reach_b);
}

bool hold_manifold(const ContactManifold& m, const ConvexShape& a, const Pose& pa, const ConvexShape& b,
                   const Pose& pb, const Pose& frame_a, double scale_a, double scale_b, double tolerance,
                   PersistentManifold& held) {
  held.clear();
  if (!m.clipped || m.count <= 0) return false;
  const ConvexShape& ref = m.reference_on_a ? a : b;
  const ConvexShape& inc = m.reference_on_a ? b : a;
  // A's planes move with frame_a (B's with pb): from the shape's pose to world to that frame
  auto kept = [&](const Plane& p, bool on_a) {
    return on_a ? to_frame(to_world(p, pa), frame_a) : p;
  };
  held.reference_on_a = m.reference_on_a;
  held.reference_face = m.reference_face, held.incident_face = m.incident_face;
  held.reference = kept(ref.face_planes[m.reference_face], m.reference_on_a);
  held.incident = kept(inc.face_planes[m.incident_face], !m.reference_on_a);
  held.on_incident = 0;
  for (int k = 0; k < m.count; ++k) {
    const std::uint64_t f = m.points[k].feature;
    if (f == kSingleFeature) return false;
    const std::uint32_t l1 = static_cast<std::uint32_t>(f >> 16) & 0xFFFFu, l2 = static_cast<std::uint32_t>(f) & 0xFFFFu;
    bool i1, i2;
    const Plane q1 = label_plane(l1, ref, m.reference_face, inc, m.incident_face, i1);
    const Plane q2 = label_plane(l2, ref, m.reference_face, inc, m.incident_face, i2);
    // a plane on the incident body belongs to A when the reference is B's
    held.first[k] = kept(q1, i1 != m.reference_on_a);
    held.second[k] = kept(q2, i2 != m.reference_on_a);
    held.on_incident |= static_cast<std::uint8_t>((i1 ? 1u : 0u) << k | (i2 ? 1u : 0u) << (4 + k));
    held.feature[k] = f;
  }
  held.count = static_cast<std::uint8_t>(m.count);
  // the planes give the clip's points back (else the labels were not understood: hold nothing)
  const Pose& fr = m.reference_on_a ? frame_a : pb;
  const Pose& fi = m.reference_on_a ? pb : frame_a;
  const Plane rw = to_world(held.reference, fr);
  const double size = a.bounding_radius + b.bounding_radius + (pa.position - pb.position).norm();
  for (int k = 0; k < m.count; ++k) {
    ManifoldPoint p;
    if (!held_point(held, k, fr, fi, rw, p) || !((p.position - m.points[k].position).norm() <= 1e-9 * size) ||
        !(std::abs(p.depth - m.points[k].depth) <= 1e-9 * size)) {
      held.clear();
      return false;
    }
  }
  hold_reference(frame_a, pb, scale_a, scale_b, tolerance, held);
  return true;
}

bool update_held_manifold(PersistentManifold& held, const ConvexShape* incident, const Pose& frame_a, const Pose& pb,
                          double scale_a, double scale_b, double reach_b, ContactManifold& out) {
  if (held.single || !within_bound(held, frame_a, pb, scale_a, scale_b, reach_b)) return false;
  const Pose& ref = held.reference_on_a ? frame_a : pb;
  const Pose& inc = held.reference_on_a ? pb : frame_a;
  const Plane rw = to_world(held.reference, ref);
  ManifoldPoint pts[PersistentManifold::kMaxPoints];
  double deepest = -INFINITY;
  for (int k = 0; k < held.count; ++k) {
    if (!held_point(held, k, ref, inc, rw, pts[k])) return false;
    deepest = std::max(deepest, pts[k].depth);
  }
  if (incident) {
    const std::uint32_t hint = held.deepest_hint < incident->vertex_count() ? held.deepest_hint : 0;
    const std::uint32_t v = incident->support(-inc.direction_to_body(rw.normal), hint);
    held.deepest_hint = v;
    const double dv = rw.offset - rw.normal.dot(inc.to_world(incident->vertices[v]));
    if (dv > deepest + 1e-9 * (incident->bounding_radius + std::abs(deepest))) return false;
  }
  out.count = out.kept = held.count;
  for (int k = 0; k < held.count; ++k) out.points[k] = pts[k];
  out.normal = out.reference_normal = held.reference_on_a ? rw.normal : Vec3(-rw.normal);
  out.clipped = true;
  out.reference_on_a = held.reference_on_a;
  out.reference_face = held.reference_face, out.incident_face = held.incident_face;
  return true;
}

}  // namespace polydem
