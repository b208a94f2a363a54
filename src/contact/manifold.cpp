#include "polydem/contact/manifold.hpp"

#include <algorithm>
#include <cmath>

#include "face_scan.hpp"
#include "polydem/contact/point_reduction.hpp"
#include "polygon_clip.hpp"

namespace polydem {

namespace {

/// Clip labels (manifold_point.hpp, kClipSideLabel): a corner packs (previous, next).
std::uint32_t pack_labels(std::uint32_t prev, std::uint32_t next) { return (prev << 16) | next; }

/// What a face hint tells about the faces' alignment with a direction d.
enum class HintResult {
  none,   ///< nothing certified: scan all faces
  exact,  ///< the hint is the face most_aligned_face(d) returns, value exact
  below,  ///< every face has normal . d < the alignment threshold
};

/// Certificates from one face h (ConvexShape::normal_radius r_h; t = |d - n_h|):
/// for every face g, n_g . d = (|n_g|^2 + |d|^2 - |n_g - d|^2) / 2, so the most
/// aligned face is the normal nearest to d; every other normal is at least
/// 2 r_h - t from d (triangle inequality). t < r_h (with a margin far above the
/// rounding of the dot products) makes h the unique maximum of the computed
/// scores, hence the full scan's answer; min(t, 2 r_h - t) large enough bounds
/// every score below `alignment`.
HintResult certify_hint(const ConvexShape& s, const Vec3& d, std::uint32_t h, double alignment,
                        detail::FaceExtreme& out) {
  if (h >= s.face_count() || s.normal_radius.size() != s.face_count()) return HintResult::none;
  const Plane& p = s.face_planes[h];
  const double r = s.normal_radius[h];
  const double t = (d - p.normal).norm();
  // 2 r (r - t) >= 2e-14 at r >= 1e-5: ten times the dot products' rounding.
  if (r >= 1e-5 && t + 1e-9 < r) {
    out = {h, p.normal.dot(d)};
    return HintResult::exact;
  }
  const double l = std::min(t, 2 * r - t);
  if (l > 0 && 0.5 * (1 + d.squaredNorm() - l * l) + 1e-12 < alignment) return HintResult::below;
  return HintResult::none;
}

ContactManifold manifold(const ConvexShape& a, const Pose& pose_a, const ConvexShape& b, const Pose& pose_b,
                         const ConvexContact& contact, ContactCache* cache, ContactWorkspace& ws,
                         const ManifoldSettings& settings) {
  ContactManifold m;
  m.normal = m.reference_normal = contact.normal;
  auto single = [&] {
    m.count = m.kept = 1;
    m.points[0] = {0.5 * (contact.point_a + contact.point_b), -contact.distance, contact.normal, kSingleFeature};
    ws.manifold_points.assign(1, m.points[0]);
    m.clipped = false;
    if (cache) cache->manifold_clipped = 0;
    return m;
  };
  if (contact.status != ContactStatus::penetrating && contact.status != ContactStatus::touching) return single();
  const Vec3 na = pose_a.direction_to_body(contact.normal);   // in A's frame
  const Vec3 nb = pose_b.direction_to_body(-contact.normal);  // in B's frame
  const double align = cache && cache->manifold_clipped ? settings.face_alignment_keep : settings.face_alignment;
  // The most aligned faces, as a scan of all faces finds them: from the
  // cached hints where their certificates hold, else by the scan.
  detail::FaceExtreme ea, eb;
  HintResult ha = HintResult::none, hb = HintResult::none;
  if (cache) {
    ha = certify_hint(a, na, cache->manifold_face_a, align, ea);
    hb = certify_hint(b, nb, cache->manifold_face_b, align, eb);
  }
  auto scan_a = [&] {
    ea = detail::most_aligned_face(a, na), ha = HintResult::exact;
    if (cache) cache->manifold_face_a = ea.face < ContactCache::kNoFace ? ea.face : ContactCache::kNoFace;
  };
  auto scan_b = [&] {
    eb = detail::most_aligned_face(b, nb), hb = HintResult::exact;
    if (cache) cache->manifold_face_b = eb.face < ContactCache::kNoFace ? eb.face : ContactCache::kNoFace;
  };
  auto below = [&](HintResult h, const detail::FaceExtreme& e) {
    return h == HintResult::below || (h == HintResult::exact && e.value < align);
  };
  // Single point when no face of either body reaches the threshold
  // (max(ca, cb) < alignment); scan only what decides it.
  auto decided_single = [&] { return below(ha, ea) && below(hb, eb); };
  if (!decided_single() && ha == HintResult::none) scan_a();
  if (!decided_single() && hb == HintResult::none) scan_b();
  if (decided_single()) return single();
  if (ha != HintResult::exact) scan_a();
  if (hb != HintResult::exact) scan_b();
  // Hysteresis: the last clip's face of a body stays while it is within
  // face_keep_angle of that body's best aligned face.
  const auto keep = [&](const ConvexShape& s, const Vec3& n, std::uint16_t used, detail::FaceExtreme& e) {
    if (used >= s.face_count() || used == e.face) return;
    const double c = s.face_planes[used].normal.dot(n);
    if (std::acos(std::clamp(c, -1.0, 1.0)) <= std::acos(std::clamp(e.value, -1.0, 1.0)) + settings.face_keep_angle)
      e = {used, c};
  };
  if (cache && cache->manifold_clipped && settings.face_keep_angle > 0) {
    const detail::FaceExtreme best_a = ea, best_b = eb;
    keep(a, na, cache->manifold_used_a, ea);
    keep(b, nb, cache->manifold_used_b, eb);
    // a reference face must still reach the threshold
    if (std::max(ea.value, eb.value) < align) ea = best_a, eb = best_b;
  }
  const double ca = ea.value, cb = eb.value;
  const std::uint32_t fa = ea.face, fb = eb.face;
  if (std::max(ca, cb) < align) return single();
  // A's face is the reference whenever it is within the threshold, B's only
  // otherwise: with two level faces a "better aligned" rule flips the
  // reference (and every point's feature id) at each rounding of the poses.
  m.reference_on_a = ca >= align || ca >= cb;
  const ConvexShape& ref = m.reference_on_a ? a : b;
  const ConvexShape& inc = m.reference_on_a ? b : a;
  const Pose& pr = m.reference_on_a ? pose_a : pose_b;
  const Pose& pi = m.reference_on_a ? pose_b : pose_a;
  m.reference_face = m.reference_on_a ? fa : fb;
  m.incident_face = m.reference_on_a ? fb : fa;
  // Work in the reference body's frame.
  const Pose inc_in_ref = relative_pose(pr, pi);
  const Plane& rp = ref.face_planes[m.reference_face];
  const Vec3 inc_normal = inc_in_ref.rotation * inc.face_planes[m.incident_face].normal;  // m, in ref's frame
  std::vector<Vec3>* cur = &ws.polygon[0];
  std::vector<Vec3>* nxt = &ws.polygon[1];
  std::vector<std::uint32_t>* lab = &ws.polygon_label[0];
  std::vector<std::uint32_t>* nlab = &ws.polygon_label[1];
  cur->clear();
  lab->clear();
  ws.incident.clear();
  {
    const auto f = inc.face(m.incident_face);
    const auto nv = static_cast<std::uint32_t>(f.size());
    for (std::uint32_t k = 0; k < nv; ++k) {
      ws.incident.push_back(inc_in_ref.rotation * inc.vertices[f[k]] + inc_in_ref.position);
      // corner k: between incident edge k - 1 (previous) and edge k (next)
      lab->push_back(pack_labels(k == 0 ? nv - 1 : k - 1, k));
    }
    *cur = ws.incident;
  }
  const auto rf = ref.face(m.reference_face);
  auto side_normal = [&](std::size_t i) {
    const Vec3& r0 = ref.vertices[rf[i]];
    const Vec3& r1 = ref.vertices[rf[i + 1 == rf.size() ? 0 : i + 1]];
    return Vec3((r1 - r0).cross(rp.normal));  // outward for a CCW face
  };
  std::vector<double>& depth = ws.depth;  // first the side distances of each pass
  // A sphere around the polygon (the mean of its corners, the farthest corner's
  // distance): a side plane it lies inside by more than a slack far above the
  // rounding of the corners' distances cannot cut it, and those distances need
  // not be computed. Clipping only shrinks the polygon, so the sphere stays
  // valid; it is refitted after each cut. With side s, its first corner r0 and
  // h = s . (c - r0), every corner has s . p - s . r0 <= h + |s| radius, and
  // the test is h < 0 and h^2 > |s|^2 k^2 with k = radius plus a slack of
  // 1e-12 (|c| + radius + the face's bounding radius) (no square root).
  Vec3 centre = Vec3::Zero();
  double reach = 0;  // k
  auto fit_sphere = [&] {
    // local sums: accumulating into the captured centre made every corner a
    // store and a reload (14 % of a quick-study run in this loop)
    const Vec3* p = cur->data();
    const std::size_t np = cur->size();
    double sx = 0, sy = 0, sz = 0;
    for (std::size_t k = 0; k < np; ++k) sx += p[k].x(), sy += p[k].y(), sz += p[k].z();
    const double n = static_cast<double>(np);
    const Vec3 c(sx / n, sy / n, sz / n);
    double r2 = 0;
    for (std::size_t k = 0; k < np; ++k) r2 = std::max(r2, (p[k] - c).squaredNorm());
    const double radius = std::sqrt(r2);
    centre = c;
    reach = radius + 1e-12 * (c.norm() + radius + ref.bounding_radius);
  };
  if (!cur->empty()) fit_sphere();
  for (std::size_t i = 0; i < rf.size() && !cur->empty(); ++i) {
    const Vec3& r0 = ref.vertices[rf[i]];
    const Vec3 side = side_normal(i);
    const double h = side.dot(centre - r0);
    if (h < 0 && h * h > side.squaredNorm() * (reach * reach)) continue;
    const double offset = side.dot(r0);
    // Each corner's distance once; a side that cuts nothing leaves the
    // polygon as it is (the clip would copy it unchanged).
    const std::size_t nc = cur->size();
    depth.resize(nc);
    bool cuts = false;
    for (std::size_t k = 0; k < nc; ++k) {
      depth[k] = side.dot((*cur)[k]) - offset;
      cuts |= depth[k] > 0;
    }
    if (!cuts) continue;
    // Sutherland-Hodgman with labels: a crossing lies on the polygon edge it
    // cuts (the next label of its start corner) and on this side.
    nxt->clear();
    nlab->clear();
    const std::uint32_t side_label = kClipSideLabel | static_cast<std::uint32_t>(i);
    for (std::size_t k = 0; k < nc; ++k) {
      const std::size_t j = k + 1 == nc ? 0 : k + 1;
      const double dp = depth[k], dq = depth[j];
      if (dp <= 0) nxt->push_back((*cur)[k]), nlab->push_back((*lab)[k]);
      const std::uint32_t edge = (*lab)[k] & 0xFFFFu;
      if (dp < 0 && dq > 0) {
        nxt->push_back(detail::crossing((*cur)[k], dp, (*cur)[j], dq));
        nlab->push_back(pack_labels(edge, side_label));
      } else if (dp > 0 && dq < 0) {
        nxt->push_back(detail::crossing((*cur)[k], dp, (*cur)[j], dq));
        nlab->push_back(pack_labels(side_label, edge));
      }
    }
    std::swap(cur, nxt);
    std::swap(lab, nlab);
    if (!cur->empty()) fit_sphere();
  }
  // Keep the points below the reference plane (within the margin), in place.
  std::vector<Vec3>& pts = *cur;
  depth.clear();
  int n = 0;
  // A corner that lies on a side plane to rounding is clipped into two
  // crossings at the same place, or kept as one, as the poses round: corners
  // within 1e-9 of the face's size of the previous kept one are one point.
  const double merge2 = 1e-18 * ref.bounding_radius * ref.bounding_radius;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double d = rp.offset - rp.normal.dot(pts[i]);
    if (d < -settings.margin) continue;
    if (n > 0 && (pts[i] - pts[n - 1]).squaredNorm() <= merge2) continue;
    pts[n] = pts[i], (*lab)[n] = (*lab)[i], depth.push_back(d), ++n;
  }
  if (n > 1 && (pts[n - 1] - pts[0]).squaredNorm() <= merge2) --n, depth.pop_back();
  if (n == 0) return single();
  // The depth gradient of each point (ManifoldPoint::direction): the point is
  // the intersection of the incident face's plane (on I) and the planes of
  // its two labels (incident edges: the plane through the edge normal to the
  // incident face, on I; reference sides, on R). Moving I by du moves the
  // planes on I, so N dp = b with b_k = N_k . du for the planes on I and 0
  // for those on R; with N^T lambda = n, d(depth) = -n . dp =
  // -(sum over planes on I of lambda_k N_k) . du.
  auto plane_of = [&](std::uint32_t label, Vec3& normal) -> bool {  // true: on I
    if (label & kClipSideLabel) {
      normal = side_normal(label & ~kClipSideLabel);
      return false;
    }
    const std::size_t nv = ws.incident.size();
    const Vec3& w0 = ws.incident[label];
    const Vec3& w1 = ws.incident[label + 1 == nv ? 0 : label + 1];
    normal = (w1 - w0).cross(inc_normal);
    return true;
  };
  const double sign_b = m.reference_on_a ? 1.0 : -1.0;  // I is B when the reference is on A
  m.clipped = true;
  if (cache) {
    cache->manifold_clipped = 1;
    cache->manifold_used_a = static_cast<std::uint16_t>(std::min<std::uint32_t>(fa, ContactCache::kNoFace));
    cache->manifold_used_b = static_cast<std::uint16_t>(std::min<std::uint32_t>(fb, ContactCache::kNoFace));
  }
  m.reference_normal = sign_b * (pr.rotation * rp.normal);
  ws.manifold_points.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const std::uint32_t l = (*lab)[k];
    Vec3 n1, n2;
    const bool i1 = plane_of(l >> 16, n1), i2 = plane_of(l & 0xFFFFu, n2);
    const Vec3& n0 = inc_normal;
    const Vec3 c12 = n1.cross(n2), c20 = n2.cross(n0), c01 = n0.cross(n1);
    const double det = n0.dot(c12);
    Vec3 dir = rp.normal;
    if (!(i1 && i2) && std::abs(det) > 1e-9 * n0.norm() * n1.norm() * n2.norm()) {
      const Vec3& nr = rp.normal;
      dir = (nr.dot(c12) / det) * n0;
      if (i1) dir += (nr.dot(c20) / det) * n1;
      if (i2) dir += (nr.dot(c01) / det) * n2;
    }
    ManifoldPoint& mp = ws.manifold_points[static_cast<std::size_t>(k)];
    mp.position = pr.to_world(pts[k]);
    mp.depth = depth[k];
    mp.direction = sign_b * (pr.rotation * dir);
    mp.feature = (std::uint64_t{m.reference_on_a} << 62) | (std::uint64_t{m.reference_face & 0x7FFFu} << 47) |
                 (std::uint64_t{m.incident_face & 0x7FFFu} << 32) | l;
  }
  m.kept = n;
  int pick[4];
  m.count = reduce_to_four(pts.data(), depth.data(), n, rp.normal, pick);
  for (int k = 0; k < m.count; ++k) m.points[k] = ws.manifold_points[static_cast<std::size_t>(pick[k])];
  return m;
}

}  // namespace

ContactManifold contact_manifold(const ConvexShape& a, const Pose& pose_a, const ConvexShape& b, const Pose& pose_b,
                                 const ConvexContact& contact, ContactWorkspace& ws,
                                 const ManifoldSettings& settings) {
  return manifold(a, pose_a, b, pose_b, contact, nullptr, ws, settings);
}

ContactManifold contact_manifold(const ConvexShape& a, const Pose& pose_a, const ConvexShape& b, const Pose& pose_b,
                                 const ConvexContact& contact, ContactCache& cache, ContactWorkspace& ws,
                                 const ManifoldSettings& settings) {
  return manifold(a, pose_a, b, pose_b, contact, &cache, ws, settings);
}

}  // namespace polydem
