#include "polydem/contact/manifold.hpp"

#include <algorithm>
#include <cmath>

#include "face_scan.hpp"
#include "polygon_clip.hpp"

namespace polydem {

namespace {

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
  m.normal = contact.normal;
  auto single = [&] {
    m.count = 1;
    m.points[0] = {0.5 * (contact.point_a + contact.point_b), -contact.distance};
    m.clipped = false;
    return m;
  };
  if (contact.status != ContactStatus::penetrating && contact.status != ContactStatus::touching) return single();
  const Vec3 na = pose_a.direction_to_body(contact.normal);   // in A's frame
  const Vec3 nb = pose_b.direction_to_body(-contact.normal);  // in B's frame
  const double align = settings.face_alignment;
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
  const double ca = ea.value, cb = eb.value;
  const std::uint32_t fa = ea.face, fb = eb.face;
  if (std::max(ca, cb) < align) return single();
  m.reference_on_a = ca >= cb;
  const ConvexShape& ref = m.reference_on_a ? a : b;
  const ConvexShape& inc = m.reference_on_a ? b : a;
  const Pose& pr = m.reference_on_a ? pose_a : pose_b;
  const Pose& pi = m.reference_on_a ? pose_b : pose_a;
  m.reference_face = m.reference_on_a ? fa : fb;
  m.incident_face = m.reference_on_a ? fb : fa;
  // Work in the reference body's frame.
  const Pose inc_in_ref = relative_pose(pr, pi);
  const Plane& rp = ref.face_planes[m.reference_face];
  std::vector<Vec3>* cur = &ws.polygon[0];
  std::vector<Vec3>* nxt = &ws.polygon[1];
  cur->clear();
  for (std::uint32_t v : inc.face(m.incident_face))
    cur->push_back(inc_in_ref.rotation * inc.vertices[v] + inc_in_ref.position);
  const auto rf = ref.face(m.reference_face);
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
    centre = Vec3::Zero();
    for (const Vec3& p : *cur) centre += p;
    centre /= static_cast<double>(cur->size());
    double r2 = 0;
    for (const Vec3& p : *cur) r2 = std::max(r2, (p - centre).squaredNorm());
    const double radius = std::sqrt(r2);
    reach = radius + 1e-12 * (centre.norm() + radius + ref.bounding_radius);
  };
  if (!cur->empty()) fit_sphere();
  for (std::size_t i = 0; i < rf.size() && !cur->empty(); ++i) {
    const Vec3& r0 = ref.vertices[rf[i]];
    const Vec3& r1 = ref.vertices[rf[i + 1 == rf.size() ? 0 : i + 1]];
    const Vec3 side = (r1 - r0).cross(rp.normal);  // outward for a CCW face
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
    nxt->clear();
    const Vec3* poly = cur->data();
    const double* dist = depth.data();
    detail::clip_polygon_by(
        nc, [&](std::size_t k) -> const Vec3& { return poly[k]; }, [&](std::size_t k) { return dist[k]; }, *nxt,
        nullptr);
    std::swap(cur, nxt);
    if (!cur->empty()) fit_sphere();
  }
  // Keep the points below the reference plane (within the margin), in place.
  std::vector<Vec3>& pts = *cur;
  depth.clear();
  int n = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double d = rp.offset - rp.normal.dot(pts[i]);
    if (d >= -settings.margin) pts[n] = pts[i], depth.push_back(d), ++n;
  }
  if (n == 0) return single();
  // Reduce to four: deepest, farthest from it, largest triangle, most outside.
  int pick[4] = {0, -1, -1, -1};
  for (int i = 1; i < n; ++i)
    if (depth[i] > depth[pick[0]]) pick[0] = i;
  int count = 1;
  if (n > 1) {
    double best = -1;
    for (int i = 0; i < n; ++i) {
      const double d = (pts[i] - pts[pick[0]]).squaredNorm();
      if (d > best) best = d, pick[1] = i;
    }
    if (best > 0) count = 2;
  }
  if (count == 2 && n > 2) {
    double best = 0;
    for (int i = 0; i < n; ++i) {
      const double ar = (pts[pick[1]] - pts[pick[0]]).cross(pts[i] - pts[pick[0]]).dot(rp.normal);
      if (std::abs(ar) > std::abs(best)) best = ar, pick[2] = i;
    }
    if (pick[2] >= 0) {
      count = 3;
      // Orient the triangle counter-clockwise about the normal.
      if (best < 0) std::swap(pick[1], pick[2]);
      double out = 0;
      for (int i = 0; i < n; ++i) {
        for (int e = 0; e < 3; ++e) {
          const Vec3& p0 = pts[pick[e]];
          const Vec3& p1 = pts[pick[(e + 1) % 3]];
          const double s = -(p1 - p0).cross(pts[i] - p0).dot(rp.normal);  // > 0: outside edge e
          if (s > out) out = s, pick[3] = i;
        }
      }
      if (pick[3] >= 0) count = 4;
    }
  }
  m.count = count;
  m.clipped = true;
  for (int k = 0; k < count; ++k) m.points[k] = {pr.to_world(pts[pick[k]]), depth[pick[k]]};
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
