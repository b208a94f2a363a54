#include "polydem/contact/convex_contact.hpp"

#include <algorithm>
#include <cmath>

#include "face_scan.hpp"
#include "gjk_fitted.hpp"

namespace polydem {
namespace {

constexpr int kMaxFacetVertices = 64;

// The penetration answer in A's frame.
struct Penetration {
  Vec3 n, pa, pb;
  double depth;
};

// The cached feature pair's facet at the current poses: its normal n and
// depth d (A's frame), the witness points and the facet's polygon. The vertex
// of a face feature follows the support (hill climbing from the cached one,
// stored back) and an edge pair must still support both bodies (within tol).
// False: no such facet.
bool feature_facet(const MinkowskiPair& pair, ContactCache& c, double tol, Penetration& out, Vec3* poly, int& count) {
  const ConvexShape& A = *pair.shape_a;
  const ConvexShape& B = *pair.shape_b;
  const Mat3& R = pair.b_in_a.rotation;
  const Vec3& t = pair.b_in_a.position;
  count = 0;
  Vec3 n;
  double d;
  switch (c.feature) {
    case ContactFeature::face_a: {
      const std::uint32_t f = c.feature_index[0];
      if (f >= A.face_count()) return false;
      const auto fv = A.face(f);
      if (fv.size() > kMaxFacetVertices) return false;
      n = A.face_planes[f].normal;
      if (c.feature_index[1] >= B.vertex_count()) return false;
      const std::uint32_t vb = B.support(-(R.transpose() * n), c.feature_index[1]);
      c.feature_index[1] = vb;
      const Vec3 b = R * B.vertices[vb] + t;
      d = A.face_planes[f].offset - n.dot(b);
      for (std::uint32_t v : fv) poly[count++] = A.vertices[v] - b;
      out.pb = b;
      out.pa = b + d * n;
      break;
    }
    case ContactFeature::face_b: {
      const std::uint32_t g = c.feature_index[0];
      if (g >= B.face_count()) return false;
      const auto fv = B.face(g);
      if (fv.size() > kMaxFacetVertices) return false;
      const Vec3 ng = R * B.face_planes[g].normal;
      n = -ng;
      if (c.feature_index[1] >= A.vertex_count()) return false;
      const std::uint32_t va = A.support(n, c.feature_index[1]);
      c.feature_index[1] = va;
      const Vec3& a = A.vertices[va];
      d = n.dot(a) + B.face_planes[g].offset + ng.dot(t);
      for (std::uint32_t v : fv) poly[count++] = a - (R * B.vertices[v] + t);
      out.pa = a;
      out.pb = a - d * n;
      break;
    }
    case ContactFeature::edge_edge: {
      const Vec3& a0 = A.vertices[c.feature_index[0]];
      const Vec3& a1 = A.vertices[c.feature_index[1]];
      const Vec3 b0 = R * B.vertices[c.feature_index[2]] + t;
      const Vec3 b1 = R * B.vertices[c.feature_index[3]] + t;
      const Vec3 ea = a1 - a0, eb = b1 - b0;
      n = ea.cross(eb);
      const double len = n.norm();
      if (!(len > 1e-12 * ea.norm() * eb.norm())) return false;  // parallel edges
      n /= len;
      if (n.dot(c.direction) < 0) n = -n;
      // Both edges must still be supporting: nothing of A beyond a0 along n,
      // nothing of B beyond b0 along -n.
      const std::uint32_t sa = A.support(n, c.feature_index[0]);
      if (n.dot(A.vertices[sa]) > n.dot(a0) + tol) return false;
      const std::uint32_t sb = B.support(-(R.transpose() * n), c.feature_index[2]);
      if (n.dot(R * B.vertices[sb] + t) < n.dot(b0) - tol) return false;
      d = n.dot(a0 - b0);
      poly[0] = a0 - b0, poly[1] = a1 - b0, poly[2] = a1 - b1, poly[3] = a0 - b1;
      count = 4;
      // Closest points of the two lines: a0 + s ea - (b0 + u eb) = d n.
      const Vec3 r = a0 - b0 - d * n;
      const double aa = ea.dot(ea), ab = ea.dot(eb), bb = eb.dot(eb);
      const double den = aa * bb - ab * ab;
      const double s = (ab * r.dot(eb) - bb * r.dot(ea)) / den;
      const double u = (aa * r.dot(eb) - ab * r.dot(ea)) / den;
      out.pa = a0 + s * ea;
      out.pb = b0 + u * eb;
      break;
    }
    default: return false;
  }
  out.n = n;
  out.depth = d;
  return true;
}

// Re-evaluates the cached feature pair at the current poses and certifies it
// (see convex_contact.hpp). Returns false when the certificate fails.
bool certify(const MinkowskiPair& pair, ContactCache& c, double tol, Penetration& out) {
  Vec3 poly[kMaxFacetVertices];
  int count = 0;
  if (!feature_facet(pair, c, tol, out, poly, count)) return false;
  const Vec3 n = out.n;
  const double d = out.depth;
  if (!(d > tol)) return false;  // shallow or separated: let GJK decide
  // Lower bound: the pyramid over the facet polygon with the far support point
  // as apex lies inside A - B; its side planes must not come closer than d.
  const Vec3 q = pair.support(-n, c.apex_a, c.apex_b).w;
  Vec3 centre = Vec3::Zero();
  for (int i = 0; i < count; ++i) centre += poly[i];
  centre /= count;
  for (int i = 0; i < count; ++i) {
    const Vec3& p = poly[i];
    const Vec3 e = poly[i + 1 == count ? 0 : i + 1] - p;
    Vec3 u = (q - p).cross(e);
    if (u.dot(centre - p) > 0) u = -u;
    const double ul = u.norm();
    if (!(ul > 0)) return false;
    if (u.dot(p) < (d - tol) * ul) return false;
  }
  return true;
}

// Finds the feature pair of A - B whose facet has normal n (A frame).
void classify(const MinkowskiPair& pair, const Vec3& n, ContactCache& c) {
  const ConvexShape& A = *pair.shape_a;
  const ConvexShape& B = *pair.shape_b;
  const Vec3 m = pair.b_in_a.rotation.transpose() * n;  // n in B's frame
  const detail::FaceExtreme ea = detail::most_aligned_face(A, n), eb = detail::most_aligned_face(B, -m);
  const std::uint32_t fa = ea.face, fb = eb.face;
  const double ca = ea.value, cb = eb.value;
  const std::uint32_t va = A.support(n, c.hint_a);
  const std::uint32_t vb = B.support(-m, c.hint_b);
  constexpr double kAligned = 1 - 1e-9;
  if (ca >= kAligned && ca >= cb) {
    c.feature = ContactFeature::face_a;
    c.feature_index[0] = fa, c.feature_index[1] = vb;
  } else if (cb >= kAligned) {
    c.feature = ContactFeature::face_b;
    c.feature_index[0] = fb, c.feature_index[1] = va;
  } else {
    // Edge-edge: each support vertex with its neighbour nearest the support plane.
    auto edge_end = [](const ConvexShape& s, std::uint32_t v, const Vec3& dir) {
      std::uint32_t best = v;
      double best_dot = -INFINITY;
      for (std::uint32_t k : s.neighbours(v)) {
        const double x = s.vertices[k].dot(dir);
        if (x > best_dot) best_dot = x, best = k;
      }
      return best;
    };
    c.feature = ContactFeature::edge_edge;
    c.feature_index[0] = va, c.feature_index[1] = edge_end(A, va, n);
    c.feature_index[2] = vb, c.feature_index[3] = edge_end(B, vb, -m);
  }
  c.hint_a = va, c.hint_b = vb;
}

ConvexContact run(const ConvexShape& a, const Pose& pose_a, const ConvexShape& b, const Pose& pose_b,
                  ContactCache& cache, EpaWorkspace& ws, const NarrowphaseSettings& settings) {
  // A cache filled for another pair of shapes holds indices that mean nothing
  // here (and may be out of range): start it afresh.
  if (!cache.fits(a, b)) cache.bind(a, b);
  const MinkowskiPair pair(a, pose_a, b, pose_b);
  const double tol = settings.relative_tolerance * pair.scale();
  ConvexContact out;
  auto finish = [&](const Vec3& n, const Vec3& pa, const Vec3& pb) {
    out.normal = pose_a.rotation * n;
    out.point_a = pose_a.to_world(pa);
    out.point_b = pose_a.to_world(pb);
  };
  if (settings.feature_cache && cache.state == CacheState::overlapping && cache.feature != ContactFeature::none) {
    Penetration p;
    if (certify(pair, cache, tol, p)) {
      cache.direction = p.n;
      out.status = ContactStatus::penetrating;
      out.distance = -p.depth;
      out.from_cache = true;
      finish(p.n, p.pa, p.pb);
      return out;
    }
  }
  const GjkSettings gs{settings.relative_tolerance, settings.gjk_max_iterations, settings.max_distance};
  const GjkResult g = detail::gjk_fitted(pair, gs, &cache);
  out.gjk_iterations = static_cast<std::uint8_t>(std::min(g.iterations, 255));
  if (g.status != GjkStatus::overlapping) {
    cache.state = CacheState::separated;
    cache.feature = ContactFeature::none;
    out.status = g.status == GjkStatus::separated            ? ContactStatus::separated
                 : g.status == GjkStatus::beyond_max_distance ? ContactStatus::beyond_max_distance
                                                              : ContactStatus::failed;
    out.distance = g.distance;
    finish(g.normal, g.point_a, g.point_b);
    return out;
  }
  const EpaSettings es{settings.relative_tolerance, settings.epa_max_iterations};
  const EpaResult e = epa(pair, g.simplex, ws, es);
  out.epa_iterations = static_cast<std::uint8_t>(std::min(e.iterations, 255));
  out.distance = -e.depth;
  finish(e.normal, e.point_a, e.point_b);
  switch (e.status) {
    case EpaStatus::converged: out.status = ContactStatus::penetrating; break;
    case EpaStatus::touching: out.status = ContactStatus::touching; break;
    default: out.status = ContactStatus::failed; break;
  }
  cache.direction = e.normal;
  cache.state = out.status == ContactStatus::penetrating ? CacheState::overlapping : CacheState::empty;
  cache.feature = ContactFeature::none;
  if (settings.feature_cache && out.status == ContactStatus::penetrating) classify(pair, e.normal, cache);
  return out;
}

}  // namespace

ConvexContact collide(const ConvexShape& a, const Pose& pose_a, const ConvexShape& b, const Pose& pose_b,
                      ContactCache& cache, ContactWorkspace& ws, const NarrowphaseSettings& settings) {
  return run(a, pose_a, b, pose_b, cache, ws.epa, settings);
}

bool feature_contact(const ConvexShape& a, const Pose& pose_a, const ConvexShape& b, const Pose& pose_b,
                     ContactCache& cache, ConvexContact& out, const NarrowphaseSettings& settings) {
  if (cache.state != CacheState::overlapping || cache.feature == ContactFeature::none || !cache.fits(a, b))
    return false;
  const MinkowskiPair pair(a, pose_a, b, pose_b);
  Penetration p;
  Vec3 poly[kMaxFacetVertices];
  int count = 0;
  if (!feature_facet(pair, cache, settings.relative_tolerance * pair.scale(), p, poly, count)) return false;
  out = ConvexContact{};
  out.status = ContactStatus::penetrating;
  out.distance = -p.depth;
  out.normal = pose_a.rotation * p.n;
  out.point_a = pose_a.to_world(p.pa);
  out.point_b = pose_a.to_world(p.pb);
  out.from_cache = true;
  return true;
}

ConvexContact collide(const ConvexShape& a, const Pose& pose_a, const ConvexShape& b, const Pose& pose_b,
                      ContactWorkspace& ws, const NarrowphaseSettings& settings) {
  ContactCache cache;
  NarrowphaseSettings s = settings;
  s.feature_cache = false;
  return run(a, pose_a, b, pose_b, cache, ws.epa, s);
}

}  // namespace polydem
