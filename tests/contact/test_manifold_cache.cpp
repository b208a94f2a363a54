// contact_manifold() with the pair's cache (certified face hints, one distance
// per corner and clip pass) against a reference written out here: every face
// of both bodies scanned for the most aligned one, then the plain
// Sutherland-Hodgman clip and the four-point reduction. The results must be
// equal bit for bit (points, depths, faces, flags) over random cut particles
// in persistent motion, face-on-face poses around the alignment threshold and
// directions halfway between two faces (ties), with good, stale and garbage
// hints. Also: ConvexShape::normal_radius against the all-pairs minimum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "polydem/contact/convex_contact.hpp"
#include "polydem/contact/manifold.hpp"
#include "polydem/contact/wall_contact.hpp"
#include "test_narrow_fixtures.hpp"

namespace polydem {
namespace {

using testing::Library;
using testing::random_rotation;
using testing::random_unit;

struct Extreme {
  std::uint32_t face = 0;
  double value = -INFINITY;
};
Extreme scan(const ConvexShape& s, const Vec3& d) {
  Extreme e;
  for (std::uint32_t f = 0; f < s.face_count(); ++f) {
    const double v = s.face_planes[f].normal.dot(d);
    if (v > e.value) e.value = v, e.face = f;
  }
  return e;
}

Vec3 crossing(const Vec3& p, double dp, const Vec3& q, double dq) {
  const bool swap = std::lexicographical_compare(q.data(), q.data() + 3, p.data(), p.data() + 3);
  const Vec3& u = swap ? q : p;
  const Vec3& v = swap ? p : q;
  const double du = swap ? dq : dp, dv = swap ? dp : dq;
  return u + (du / (du - dv)) * (v - u);
}

std::vector<Vec3> clip(const std::vector<Vec3>& poly, const Vec3& n, double off) {
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const std::size_t j = i + 1 == poly.size() ? 0 : i + 1;
    const double dp = n.dot(poly[i]) - off, dq = n.dot(poly[j]) - off;
    if (dp <= 0) out.push_back(poly[i]);
    if ((dp < 0 && dq > 0) || (dp > 0 && dq < 0)) out.push_back(crossing(poly[i], dp, poly[j], dq));
  }
  return out;
}

/// The manifold as the documented algorithm defines it, with full face scans.
ContactManifold reference(const ConvexShape& a, const Pose& pa, const ConvexShape& b, const Pose& pb,
                          const ConvexContact& c, const ManifoldSettings& settings = {}) {
  ContactManifold m;
  m.normal = c.normal;
  const Extreme ea = scan(a, pa.direction_to_body(c.normal)), eb = scan(b, pb.direction_to_body(-c.normal));
  auto single = [&] {
    m.count = 1;
    m.points[0] = {0.5 * (c.point_a + c.point_b), -c.distance};
    m.clipped = false;
    return m;
  };
  if (c.status != ContactStatus::penetrating && c.status != ContactStatus::touching) return single();
  if (std::max(ea.value, eb.value) < settings.face_alignment) return single();
  m.reference_on_a = ea.value >= settings.face_alignment || ea.value >= eb.value;
  const ConvexShape& ref = m.reference_on_a ? a : b;
  const ConvexShape& inc = m.reference_on_a ? b : a;
  const Pose& pr = m.reference_on_a ? pa : pb;
  const Pose& pi = m.reference_on_a ? pb : pa;
  m.reference_face = m.reference_on_a ? ea.face : eb.face;
  m.incident_face = m.reference_on_a ? eb.face : ea.face;
  const Pose rel = relative_pose(pr, pi);
  const Plane& rp = ref.face_planes[m.reference_face];
  std::vector<Vec3> poly;
  for (std::uint32_t v : inc.face(m.incident_face)) poly.push_back(rel.rotation * inc.vertices[v] + rel.position);
  const auto rf = ref.face(m.reference_face);
  for (std::size_t i = 0; i < rf.size() && !poly.empty(); ++i) {
    const Vec3& r0 = ref.vertices[rf[i]];
    const Vec3& r1 = ref.vertices[rf[i + 1 == rf.size() ? 0 : i + 1]];
    const Vec3 side = (r1 - r0).cross(rp.normal);
    poly = clip(poly, side, side.dot(r0));
  }
  std::vector<Vec3> pts;
  std::vector<double> depth;
  for (const Vec3& p : poly) {
    const double d = rp.offset - rp.normal.dot(p);
    if (d >= -settings.margin) pts.push_back(p), depth.push_back(d);
  }
  const int n = static_cast<int>(pts.size());
  if (n == 0) return single();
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
      if (best < 0) std::swap(pick[1], pick[2]);
      double out = 0;
      for (int i = 0; i < n; ++i)
        for (int e = 0; e < 3; ++e) {
          const Vec3& p0 = pts[pick[e]];
          const Vec3& p1 = pts[pick[(e + 1) % 3]];
          const double s = -(p1 - p0).cross(pts[i] - p0).dot(rp.normal);
          if (s > out) out = s, pick[3] = i;
        }
      if (pick[3] >= 0) count = 4;
    }
  }
  m.count = count;
  m.clipped = true;
  for (int k = 0; k < count; ++k) m.points[k] = {pr.to_world(pts[pick[k]]), depth[pick[k]]};
  return m;
}

bool same_bits(const Vec3& x, const Vec3& y) { return std::memcmp(x.data(), y.data(), 3 * sizeof(double)) == 0; }
bool same_bits(double x, double y) { return std::memcmp(&x, &y, sizeof(double)) == 0; }

/// Equal bit for bit; returns a description of the first difference.
std::string difference(const ContactManifold& x, const ContactManifold& y) {
  if (x.count != y.count) return "count " + std::to_string(x.count) + " vs " + std::to_string(y.count);
  if (x.clipped != y.clipped) return "clipped flag";
  if (!same_bits(x.normal, y.normal)) return "normal";
  if (x.clipped) {
    if (x.reference_on_a != y.reference_on_a) return "reference body";
    if (x.reference_face != y.reference_face) return "reference face";
    if (x.incident_face != y.incident_face) return "incident face";
  }
  for (int k = 0; k < x.count; ++k) {
    if (!same_bits(x.points[k].position, y.points[k].position)) return "point " + std::to_string(k);
    if (!same_bits(x.points[k].depth, y.points[k].depth)) return "depth " + std::to_string(k);
  }
  return "";
}

std::vector<const ConvexShape*> cut_shapes() {
  const Library& lib = Library::get();
  std::vector<const ConvexShape*> s;
  for (const auto& p : lib.coarse) s.push_back(&p.shape);
  for (const auto& p : lib.fine) s.push_back(&p.shape);
  return s;
}

TEST(NormalRadius, IsHalfTheNearestOtherNormal) {
  const Library& lib = Library::get();
  std::vector<const ConvexShape*> shapes = cut_shapes();
  for (const auto& h : lib.hulls) shapes.push_back(&h);
  const ConvexShape box = testing::box_shape({1, 2, 3});
  shapes.push_back(&box);
  for (const ConvexShape* s : shapes) {
    ASSERT_EQ(s->normal_radius.size(), s->face_count());
    for (std::size_t f = 0; f < s->face_count(); ++f) {
      double best = INFINITY;
      for (std::size_t g = 0; g < s->face_count(); ++g)
        if (g != f) best = std::min(best, (s->face_planes[f].normal - s->face_planes[g].normal).norm());
      EXPECT_NEAR(s->normal_radius[f], 0.5 * best, 1e-15) << "face " << f;
    }
  }
  // The box: neighbouring normals are perpendicular, |n_f - n_g| = sqrt 2.
  for (double r : box.normal_radius) EXPECT_NEAR(r, 0.5 * std::sqrt(2.0), 1e-15);
}

// Random overlapping pairs of cut particles moving slowly (B drifts and
// turns), the cache carried along as in a time-stepping loop; every step
// compared with the reference. Every few pairs the hints are scrambled.
TEST(ManifoldCache, PersistentMotionMatchesFullScan) {
  const std::vector<const ConvexShape*> shapes = cut_shapes();
  Random rng(4242);
  ContactWorkspace ws;
  const int pairs = testing::kSanitized ? 40 : 300, steps = 40;
  int clipped = 0, compared = 0;
  for (int k = 0; k < pairs; ++k) {
    const ConvexShape& a = *shapes[rng.below(shapes.size())];
    const ConvexShape& b = *shapes[rng.below(shapes.size())];
    Pose pa, pb;
    testing::place(a, b, rng, 2e-3 * (a.bounding_radius + b.bounding_radius), pa, pb);
    ContactCache cache;
    const double size = a.bounding_radius + b.bounding_radius;
    const Vec3 v = random_unit(rng) * rng.uniform(0, 1e-4) * size;
    const Eigen::AngleAxisd w(rng.uniform(0, 3e-3), random_unit(rng));
    for (int s = 0; s < steps; ++s) {
      const ConvexContact c = collide(a, pa, b, pb, cache, ws);
      if (k % 7 == 3 && s % 5 == 2) {
        cache.manifold_face_a = static_cast<std::uint16_t>(rng.below(70000));
        cache.manifold_face_b = static_cast<std::uint16_t>(rng.below(a.face_count()));
      }
      const ContactManifold fast = contact_manifold(a, pa, b, pb, c, cache, ws);
      const ContactManifold ref = reference(a, pa, b, pb, c);
      ASSERT_EQ(difference(fast, ref), "") << "pair " << k << " step " << s;
      ASSERT_EQ(difference(contact_manifold(a, pa, b, pb, c, ws), ref), "") << "no cache, pair " << k;
      clipped += ref.clipped, ++compared;
      pb.position += v;
      pb.rotation = w.toRotationMatrix() * pb.rotation;
    }
  }
  EXPECT_GT(clipped, 0);
  EXPECT_GT(compared, 0);
}

// B rests a face on a face of A, tilted by angles spread over the alignment
// threshold (acos 0.9998 = 1.15 deg), with the normal given as the reference
// face's own (face-face) or tilted; the contact normal fabricated so that the
// face choice is decided right at the threshold and between neighbours.
TEST(ManifoldCache, FaceOnFaceAroundTheThresholdMatchesFullScan) {
  const std::vector<const ConvexShape*> shapes = cut_shapes();
  Random rng(77);
  ContactWorkspace ws;
  const int poses = testing::kSanitized ? 100 : 1500;
  int clipped = 0, single = 0;
  for (int k = 0; k < poses; ++k) {
    const ConvexShape& a = *shapes[rng.below(shapes.size())];
    const ConvexShape& b = *shapes[rng.below(shapes.size())];
    // half of the time a cut face (the face with the most corners: polygon on polygon)
    auto pick = [&](const ConvexShape& s) {
      std::uint32_t f = static_cast<std::uint32_t>(rng.below(s.face_count()));
      if (rng.uniform(0, 1) < 0.5)
        for (std::uint32_t g = 0; g < s.face_count(); ++g)
          if (s.face(g).size() > s.face(f).size()) f = g;
      return f;
    };
    const std::uint32_t fa = pick(a), fb = pick(b);
    // A's face fa turned to +z, B's face fb to -z, B tilted and spun about z.
    Pose pa, pb;
    pa.rotation = Eigen::Quaterniond::FromTwoVectors(a.face_planes[fa].normal, Vec3::UnitZ()).toRotationMatrix();
    const double tilt = rng.uniform(0, 2.5) * M_PI / 180;
    const Mat3 turn = (Eigen::AngleAxisd(rng.uniform(0, 2 * M_PI), Vec3::UnitZ()) *
                       Eigen::AngleAxisd(tilt, Vec3(1, 0, 0)))
                          .toRotationMatrix();
    pb.rotation =
        turn * Eigen::Quaterniond::FromTwoVectors(b.face_planes[fb].normal, -Vec3::UnitZ()).toRotationMatrix();
    const Vec3 ca = pa.rotation * a.vertices[a.face(fa)[0]];
    const Vec3 cb = pb.rotation * b.vertices[b.face(fb)[0]];
    pa.position = Vec3::Zero();
    pb.position = ca - cb + Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), -1e-4) * 1e-3;
    ConvexContact c;
    c.status = ContactStatus::penetrating;
    const double mix = rng.uniform(0, 1);
    c.normal = (Vec3::UnitZ() * (1 - mix) + (turn * Vec3::UnitZ()) * mix).normalized();
    c.distance = -1e-6;
    c.point_a = c.point_b = ca;
    ContactCache cache;
    // good hints, then swapped, then none
    for (int h = 0; h < 3; ++h) {
      if (h == 0) cache.manifold_face_a = static_cast<std::uint16_t>(fa), cache.manifold_face_b = static_cast<std::uint16_t>(fb);
      if (h == 1) cache.manifold_face_a = static_cast<std::uint16_t>(fb % a.face_count()), cache.manifold_face_b = static_cast<std::uint16_t>(fa % b.face_count());
      if (h == 2) cache.manifold_face_a = cache.manifold_face_b = ContactCache::kNoFace;
      const ContactManifold ref = reference(a, pa, b, pb, c);
      ASSERT_EQ(difference(contact_manifold(a, pa, b, pb, c, cache, ws), ref), "") << "pose " << k << " hint " << h;
      clipped += ref.clipped, single += !ref.clipped;
    }
  }
  EXPECT_GT(clipped, poses / 4);
  EXPECT_GT(single, poses / 4);
}

// Directions halfway between two faces of A that share an edge (the scores
// tie up to rounding), nudged by 1e-14 .. 1e-6 rad to either side, with each
// of the two faces as the hint: the lowest index of the tie or the nearer
// face, exactly as the scan decides. Thresholds below the tie's score force
// the clip, so the choice shows in the result.
TEST(ManifoldCache, NearlyTiedFacesMatchFullScan) {
  const std::vector<const ConvexShape*> shapes = cut_shapes();
  Random rng(5);
  ContactWorkspace ws;
  const int poses = testing::kSanitized ? 100 : 1000;
  const ConvexShape& b = *shapes[0];
  int differing_choice = 0;
  for (int k = 0; k < poses; ++k) {
    const ConvexShape& a = *shapes[rng.below(shapes.size())];
    const std::uint32_t f = static_cast<std::uint32_t>(rng.below(a.face_count()));
    // a neighbour of f across its first edge
    const auto fv = a.face(f);
    std::uint32_t g = f;
    for (std::uint32_t h = 0; h < a.face_count() && g == f; ++h) {
      if (h == f) continue;
      const auto hv = a.face(h);
      for (std::size_t i = 0; i < hv.size(); ++i)
        if (hv[i] == fv[1] && hv[(i + 1) % hv.size()] == fv[0]) g = h;
    }
    ASSERT_NE(g, f);
    const Vec3 nf = a.face_planes[f].normal, ng = a.face_planes[g].normal;
    const Vec3 axis = nf.cross(ng).normalized();
    const double eps = std::pow(10.0, rng.uniform(-14, -6)) * (rng.uniform(0, 1) < 0.5 ? -1 : 1);
    const Vec3 d = Eigen::AngleAxisd(eps, axis) * (nf + ng).normalized();
    Pose pa{random_rotation(rng), Vec3::Zero()};
    Pose pb{random_rotation(rng), Vec3(0.03, 0, 0)};
    ConvexContact c;
    c.status = ContactStatus::penetrating;
    c.normal = pa.rotation * d;
    c.distance = -1e-6;
    c.point_a = c.point_b = Vec3::Zero();
    ManifoldSettings settings;
    settings.face_alignment = std::min(0.9998, nf.dot(d) - 1e-3);  // always clip
    settings.margin = 1.0;                                            // keep every clipped point
    for (std::uint32_t hint : {f, g}) {
      ContactCache cache;
      cache.manifold_face_a = static_cast<std::uint16_t>(hint);
      const ContactManifold ref = reference(a, pa, b, pb, c, settings);
      const ContactManifold fast = contact_manifold(a, pa, b, pb, c, cache, ws, settings);
      ASSERT_EQ(difference(fast, ref), "") << "pose " << k << " hint " << hint;
      if (ref.reference_on_a && ref.reference_face != hint) ++differing_choice;
    }
  }
  EXPECT_GT(differing_choice, 0);  // the hint was wrong at times and was not taken
}

// Hysteresis (ManifoldSettings::face_alignment_keep): a contact whose last
// manifold was clipped keeps clipping until the faces are past the looser
// threshold; without cache, or after a single point, the entering one holds.
// Two cubes, B tilted by 2 theta about x, the normal halfway between the
// faces (theta from each).
TEST(ManifoldCache, ClippedContactKeepsItsFacesToTheLooserThreshold) {
  const ConvexShape cube = testing::box_shape(Vec3(0.01, 0.01, 0.01));
  ContactWorkspace ws;
  ManifoldSettings settings;
  settings.face_alignment = std::cos(1.1 * M_PI / 180);
  settings.face_alignment_keep = std::cos(2.2 * M_PI / 180);
  auto at = [&](double theta_deg, ContactCache* cache) {
    const double t = theta_deg * M_PI / 180;
    const Pose pa{Mat3::Identity(), Vec3::Zero()};
    const Pose pb{Eigen::AngleAxisd(2 * t, Vec3::UnitX()).toRotationMatrix(), Vec3(0, 0, 0.0199)};
    ConvexContact c;
    c.status = ContactStatus::penetrating;
    c.normal = Eigen::AngleAxisd(t, Vec3::UnitX()) * Vec3::UnitZ();
    c.distance = -1e-4;
    c.point_a = c.point_b = Vec3(0, 0, 0.01);
    return cache ? contact_manifold(cube, pa, cube, pb, c, *cache, ws, settings)
                 : contact_manifold(cube, pa, cube, pb, c, ws, settings);
  };
  ContactCache cache;
  EXPECT_TRUE(at(0.8, &cache).clipped);   // within the entering threshold
  EXPECT_TRUE(at(1.6, &cache).clipped);   // kept: within the looser one
  EXPECT_FALSE(at(1.6, nullptr).clipped); // no history: the entering threshold
  EXPECT_FALSE(at(2.5, &cache).clipped);  // past the looser one: the single point
  EXPECT_FALSE(at(1.6, &cache).clipped);  // and not back until within 1.1 degrees
  EXPECT_TRUE(at(1.0, &cache).clipped);
}

// A body whose underside is two faces 2 degrees apart (a shallow ridge along
// y) pressed on a cube's top face, the normal tilted about y by phi: the
// better aligned underside face changes sign with phi. With the clip's faces
// kept (face_keep_angle 1 degree), the face in use stays until the other is
// better by more than 1 degree (|phi| > 0.5 degrees here); without a cache,
// or with no keep angle, the best face is taken at every phi.
TEST(ManifoldCache, ClippedContactKeepsItsFacesWithinTheKeepAngle) {
  const ConvexShape cube = testing::box_shape(Vec3(0.01, 0.01, 0.01));
  const double lift = 0.01 * std::tan(M_PI / 180);  // the underside's corners over its ridge
  std::vector<Vec3> pts;
  for (double y : {-0.01, 0.01}) {
    pts.emplace_back(-0.01, y, 0.01), pts.emplace_back(0.01, y, 0.01);
    pts.emplace_back(-0.01, y, -0.01 + lift), pts.emplace_back(0.01, y, -0.01 + lift), pts.emplace_back(0, y, -0.01);
  }
  const ConvexShape ridge = ConvexShape::from_points(pts);
  // the underside faces: normals (-sin 1, 0, -cos 1) (x < 0) and (sin 1, 0, -cos 1)
  std::uint32_t left = 0, right = 0;
  for (std::uint32_t f = 0; f < ridge.face_count(); ++f) {
    const Vec3& n = ridge.face_planes[f].normal;
    if (n.z() < -0.99 && n.x() < 0) left = f;
    if (n.z() < -0.99 && n.x() > 0) right = f;
  }
  ASSERT_NE(left, right);
  ContactWorkspace ws;
  ManifoldSettings settings;
  settings.face_alignment = std::cos(1.1 * M_PI / 180);
  settings.face_alignment_keep = std::cos(2.2 * M_PI / 180);
  settings.face_keep_angle = M_PI / 180;
  auto at = [&](double phi_deg, ContactCache* cache, const ManifoldSettings& st) {
    const Pose pa{Mat3::Identity(), Vec3::Zero()};
    const Pose pb{Mat3::Identity(), Vec3(0, 0, 0.0195)};  // every underside corner below the cube's top
    ConvexContact c;
    c.status = ContactStatus::penetrating;
    c.normal = Eigen::AngleAxisd(phi_deg * M_PI / 180, Vec3::UnitY()) * Vec3::UnitZ();
    c.distance = -5e-4;
    c.point_a = c.point_b = Vec3(0, 0, 0.01);
    const ContactManifold m = cache ? contact_manifold(cube, pa, ridge, pb, c, *cache, ws, st)
                                    : contact_manifold(cube, pa, ridge, pb, c, ws, st);
    EXPECT_TRUE(m.clipped && m.reference_on_a) << phi_deg;
    EXPECT_EQ(m.count, 4) << phi_deg;  // the incident face's four corners, all below
    return m.incident_face;
  };
  // -n in B's frame is (-sin phi, 0, -cos phi): the left face is best for phi > 0
  ContactCache cache;
  EXPECT_EQ(at(0.2, &cache, settings), left);
  EXPECT_EQ(at(-0.2, &cache, settings), left);     // kept: the right face is better by 0.4 degrees
  EXPECT_EQ(at(-0.2, nullptr, settings), right);   // no history: the best
  EXPECT_EQ(at(-0.45, &cache, settings), left);    // better by 0.9 degrees: still kept
  EXPECT_EQ(at(-0.6, &cache, settings), right);    // by 1.2 degrees: switched
  EXPECT_EQ(at(0.2, &cache, settings), right);     // and kept the other way
  ManifoldSettings none = settings;
  none.face_keep_angle = 0;
  ContactCache fresh;
  EXPECT_EQ(at(0.2, &fresh, none), left);
  EXPECT_EQ(at(-0.2, &fresh, none), right);
}

}  // namespace
}  // namespace polydem

namespace polydem {
namespace {

// wall_vertex_contact (the walk from the deepest vertex) against the scan of
// all vertices in index order, bit for bit: random poses of cut particles
// (levels 1-3), planes from just touching to deep (the walk's fallback),
// faces lying flat in the plane (many vertices at depth 0 up to rounding),
// good and garbage hints.
TEST(WallVertexContact, WalkMatchesTheScanOfAllVertices) {
  const Library& lib = Library::get();
  std::vector<const ConvexShape*> shapes;
  for (const auto& p : lib.coarse) shapes.push_back(&p.shape);
  for (const auto& p : lib.fine) shapes.push_back(&p.shape);
  ParticleSpec spec;
  spec.sphere = {SphereTessellation::icosphere, 3, SphereFit::inscribed};
  spec.curved_volume = false;
  const CutParticle fine3 = ParticleFactory(spec).make(0.01, 3);
  shapes.push_back(&fine3.shape);
  Random rng(31);
  const int poses = testing::kSanitized ? 300 : 4000;
  int touching = 0, flat = 0, many = 0;
  for (int k = 0; k < poses; ++k) {
    const ConvexShape& s = *shapes[rng.below(shapes.size())];
    Pose pose{random_rotation(rng), Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)) * 0.02};
    Plane wall{random_unit(rng), 0};
    if (k % 4 == 1) {  // a face flat on the wall
      const std::uint32_t f = static_cast<std::uint32_t>(rng.below(s.face_count()));
      wall.normal = -(pose.rotation * s.face_planes[f].normal);
    }
    // the deepest vertex is offset + h below the plane: place the plane by that depth
    const double h = testing::extent(s, pose.rotation, -wall.normal) - wall.normal.dot(pose.position);
    const double depth = k % 4 == 1 ? std::pow(10.0, rng.uniform(-16, -3)) * s.bounding_radius
                                    : rng.uniform(-0.05, 1.2) * s.bounding_radius;
    wall.offset = -h + depth;
    const std::uint32_t hint = static_cast<std::uint32_t>(rng.below(s.vertex_count() + 5));
    const WallContact fast = wall_vertex_contact(s, pose, wall, hint);
    // the reference scan
    const Vec3 nb = pose.direction_to_body(wall.normal);
    const double off = wall.offset - wall.normal.dot(pose.position);
    double max_depth = -INFINITY;
    std::uint32_t deepest = 0;
    std::vector<std::uint32_t> ids;
    std::vector<double> deps;
    for (std::uint32_t v = 0; v < s.vertex_count(); ++v) {
      const double d = off - nb.dot(s.vertices[v]);
      if (d > max_depth) max_depth = d, deepest = v;
      if (d > 0) ids.push_back(v), deps.push_back(d);
    }
    ASSERT_TRUE(same_bits(fast.max_depth, max_depth)) << "pose " << k;
    ASSERT_TRUE(same_bits(fast.deepest_point, pose.to_world(s.vertices[deepest]))) << "pose " << k;
    ASSERT_EQ(fast.vertex_count, static_cast<int>(ids.size())) << "pose " << k;
    for (std::size_t i = 0; i < std::min<std::size_t>(ids.size(), WallContact::kMaxVertices); ++i) {
      ASSERT_EQ(fast.vertices[i], ids[i]) << "pose " << k;
      ASSERT_TRUE(same_bits(fast.depths[i], deps[i])) << "pose " << k;
    }
    touching += !ids.empty(), flat += k % 4 == 1 && ids.size() >= 3, many += ids.size() > 64;
  }
  EXPECT_GT(touching, poses / 2);
  EXPECT_GT(flat, poses / 20);
  EXPECT_GT(many, 0);
  std::printf("%d poses: %d touching, %d faces flat, %d with more than 64 vertices below\n", poses, touching, flat, many);
}

}  // namespace
}  // namespace polydem
