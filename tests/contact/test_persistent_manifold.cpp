// Held manifolds (persistent_manifold.hpp) against a fresh query and clip at
// the same poses.
//
// Poses: B (a cut particle) pressed by up to 1 % of its size into a random
// face of A, tilted by up to 0.8 degree, so that the contact clips; then B
// moved by a random rigid motion of 1e-7 to 1e-3 of its size. Wherever the
// fresh clip at the moved pose has the same faces and a point with the same
// feature id (the same three planes), the held point must be that point: the
// same position, depth and depth gradient to rounding, for every kind
// (incident vertices, incident edges crossing reference sides, reference
// corners inside the incident face). The motion bound must refuse a
// tolerance just below the motion and a grown body.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "polydem/contact/convex_contact.hpp"
#include "polydem/contact/manifold.hpp"
#include "polydem/contact/persistent_manifold.hpp"
#include "test_narrow_fixtures.hpp"

namespace polydem {
namespace {

using testing::Library;
using testing::random_unit;

/// How many of a clipped point's two plane labels are reference sides
/// (manifold_point.hpp): 0 an incident vertex, 1 a crossing, 2 a reference corner.
int side_labels(std::uint64_t feature) {
  const std::uint32_t l = static_cast<std::uint32_t>(feature);
  return ((l >> 16) & kClipSideLabel ? 1 : 0) + (l & kClipSideLabel ? 1 : 0);
}

struct Pressed {
  Pose pa, pb;
  ConvexContact cc;
  ContactManifold man;
};

/// B pressed into a random face of A (see the top of the file); false when the
/// pose does not clip.
bool press(const ConvexShape& sa, const ConvexShape& sb, Random& rng, ContactWorkspace& ws, Pressed& out) {
  const std::uint32_t f = static_cast<std::uint32_t>(rng.below(sa.face_count()));
  const auto fv = sa.face(f);
  Vec3 centre = Vec3::Zero();
  for (std::uint32_t v : fv) centre += sa.vertices[v];
  centre /= static_cast<double>(fv.size());
  const Vec3 nf = sa.face_planes[f].normal;
  const Vec3 t1 = nf.unitOrthogonal();
  const Vec3 u = Eigen::AngleAxisd(rng.uniform(0, 1) * std::numbers::pi / 180, t1) * nf;
  // B's face most opposed to u, turned to face -u exactly, then tilted
  std::uint32_t g = 0;
  const Mat3 r0 = testing::random_rotation(rng);
  for (std::uint32_t k = 1; k < sb.face_count(); ++k)
    if ((r0 * sb.face_planes[k].normal).dot(u) < (r0 * sb.face_planes[g].normal).dot(u)) g = k;
  const Mat3 turn = Eigen::Quaterniond::FromTwoVectors(r0 * sb.face_planes[g].normal, -u).toRotationMatrix();
  const Mat3 tilt = Eigen::AngleAxisd(rng.uniform(0, 0.8) * std::numbers::pi / 180, random_unit(rng)).toRotationMatrix();
  const Mat3 rb = tilt * turn * r0;
  std::uint32_t lo = 0;
  for (std::uint32_t i = 1; i < sb.vertex_count(); ++i)
    if ((rb * sb.vertices[i]).dot(u) < (rb * sb.vertices[lo]).dot(u)) lo = i;
  const double r = sb.bounding_radius;
  const Vec3 lateral = rng.uniform(-0.3, 0.3) * r * t1;
  out.pa = Pose{Mat3::Identity(), Vec3::Zero()};
  out.pb = Pose{rb, Vec3(centre + lateral - rng.uniform(0.001, 0.01) * r * u - rb * sb.vertices[lo])};
  out.cc = collide(sa, out.pa, sb, out.pb, ws);
  if (out.cc.status != ContactStatus::penetrating || !(out.cc.distance < 0)) return false;
  out.man = contact_manifold(sa, out.pa, sb, out.pb, out.cc, ws);
  return out.man.clipped && out.man.count > 1;
}

Pose moved(const Pose& p, Random& rng, double distance, double angle) {
  const Mat3 turn = Eigen::AngleAxisd(angle, random_unit(rng)).toRotationMatrix();
  return Pose{turn * p.rotation, p.position + distance * random_unit(rng)};
}

TEST(PersistentManifold, HeldPointsAreTheFreshClipsWhileItsTopologyLasts) {
  const Library& lib = Library::get();
  Random rng(11);
  ContactWorkspace ws;
  int cases = 0, matched = 0, refused = 0, kinds[3] = {0, 0, 0};
  double worst_position = 0, worst_depth = 0, worst_direction = 0;
  const int tries = kSanitized ? 300 : 3000;
  for (int t = 0; t < tries; ++t) {
    const ConvexShape& sa = lib.fine[rng.below(lib.fine.size())].shape;
    const ConvexShape& sb = lib.fine[rng.below(lib.fine.size())].shape;
    Pressed p;
    if (!press(sa, sb, rng, ws, p)) continue;
    PersistentManifold held;
    ASSERT_TRUE(hold_manifold(p.man, sa, p.pa, sb, p.pb, p.pa, 1, 1, 1.0, held));
    const double r = sb.bounding_radius;
    const double size = r * std::pow(10.0, rng.uniform(-7, -3));
    const Pose pb = moved(p.pb, rng, size, size / r);
    const Pose rel0 = relative_pose(p.pa, p.pb), rel1 = relative_pose(p.pa, pb);
    const double bound = (rel1.rotation - rel0.rotation).norm() * r + (rel1.position - rel0.position).norm();
    ContactManifold out;
    held.tolerance = 0.999 * bound;
    EXPECT_FALSE(update_held_manifold(held, nullptr, p.pa, pb, 1, 1, r, out));
    held.tolerance = 2 * bound;
    EXPECT_FALSE(update_held_manifold(held, nullptr, p.pa, pb, 1, 1.001, r, out)) << "a grown body is held";
    held.tolerance = 1.001 * bound;
    if (!update_held_manifold(held, nullptr, p.pa, pb, 1, 1, r, out)) {
      ++refused;
      continue;
    }
    ++cases;
    ASSERT_EQ(out.count, p.man.count);
    const ConvexContact cc = collide(sa, p.pa, sb, pb, ws);
    if (cc.status != ContactStatus::penetrating) continue;
    const ContactManifold fresh = contact_manifold(sa, p.pa, sb, pb, cc, ws);
    if (!fresh.clipped || fresh.reference_face != p.man.reference_face || fresh.incident_face != p.man.incident_face ||
        fresh.reference_on_a != p.man.reference_on_a)
      continue;
    for (int k = 0; k < out.count; ++k)
      for (int j = 0; j < fresh.count; ++j) {
        if (fresh.points[j].feature != out.points[k].feature) continue;
        ++matched;
        ++kinds[side_labels(out.points[k].feature)];
        worst_position = std::max(worst_position, (fresh.points[j].position - out.points[k].position).norm() / r);
        worst_depth = std::max(worst_depth, std::abs(fresh.points[j].depth - out.points[k].depth) / r);
        worst_direction = std::max(worst_direction, (fresh.points[j].direction - out.points[k].direction).norm());
      }
    EXPECT_LT((out.reference_normal - fresh.reference_normal).norm(), 1e-12);
  }
  std::printf("%d held cases (%d refused at the bound), %d points matched a fresh clip's (%d incident vertices, %d "
              "crossings, %d reference corners): worst differences: position %.2e r, depth %.2e r, direction %.2e\n",
              cases, refused, matched, kinds[0], kinds[1], kinds[2], worst_position, worst_depth, worst_direction);
  EXPECT_EQ(refused, 0);
  EXPECT_GT(cases, tries / 10);
  EXPECT_GT(kinds[0], cases / 4);
  EXPECT_GT(kinds[1], cases / 4);
  EXPECT_GT(kinds[2], 10);
  EXPECT_LT(worst_position, 1e-12);
  EXPECT_LT(worst_depth, 1e-12);
  EXPECT_LT(worst_direction, 1e-9);
}

// A held single point (feature_contact()) against collide() with the same
// cache: random overlapping pairs of cut spheres, their cache certified, then
// B moved by 1e-7 to 1e-3 of its size. Wherever collide() certifies the same
// feature (its vertex following the support in both), the two answers are
// the same to rounding; the depth's gradient is the normal (finite
// differences of a translation of B).
TEST(PersistentManifold, HeldSinglePointIsTheCertifiedFeaturesAnswer) {
  const Library& lib = Library::get();
  Random rng(12);
  ContactWorkspace ws;
  int cases = 0, same = 0;
  double worst_depth = 0, worst_normal = 0, worst_point = 0, worst_gradient = 0;
  const int tries = kSanitized ? 300 : 3000;
  for (int t = 0; t < tries; ++t) {
    const ConvexShape& sa = lib.fine[rng.below(lib.fine.size())].shape;
    const ConvexShape& sb = lib.fine[rng.below(lib.fine.size())].shape;
    Pose pa, pb;
    testing::place(sa, sb, rng, rng.uniform(1e-4, 1e-2) * sb.bounding_radius, pa, pb);
    ContactCache cache;
    collide(sa, pa, sb, pb, cache, ws);
    const ConvexContact c1 = collide(sa, pa, sb, pb, cache, ws);
    if (!c1.from_cache) continue;
    ++cases;
    const double r = sb.bounding_radius;
    const double size = r * std::pow(10.0, rng.uniform(-7, -3));
    const Pose pm = moved(pb, rng, size, size / r);
    ContactCache hc = cache;
    ConvexContact held;
    if (!feature_contact(sa, pa, sb, pm, hc, held)) continue;  // an edge pair no longer supporting
    // the depth's gradient: moving B by e along u changes the depth by -e normal . u
    const Vec3 u = random_unit(rng);
    const double e = 1e-9 * r;
    ContactCache hc2 = hc;
    ConvexContact h2;
    ASSERT_TRUE(feature_contact(sa, pa, sb, Pose{pm.rotation, pm.position + e * u}, hc2, h2));
    if (hc2.feature_index[1] == hc.feature_index[1])
      worst_gradient = std::max(worst_gradient, std::abs((-h2.distance + held.distance) / e + held.normal.dot(u)));
    ContactCache c = cache;
    const ConvexContact fresh = collide(sa, pa, sb, pm, c, ws);
    if (!fresh.from_cache || c.feature != hc.feature || c.feature_index[0] != hc.feature_index[0] ||
        c.feature_index[1] != hc.feature_index[1] || c.feature_index[2] != hc.feature_index[2] ||
        c.feature_index[3] != hc.feature_index[3])
      continue;
    ++same;
    worst_depth = std::max(worst_depth, std::abs(fresh.distance - held.distance) / r);
    worst_normal = std::max(worst_normal, (fresh.normal - held.normal).norm());
    worst_point = std::max(worst_point, ((fresh.point_a + fresh.point_b) - (held.point_a + held.point_b)).norm() / r);
  }
  std::printf("%d certified pairs, %d with the same feature after the motion: worst differences: depth %.2e r, "
              "normal %.2e, mid point %.2e r; depth gradient against the normal %.2e\n",
              cases, same, worst_depth, worst_normal, worst_point, worst_gradient);
  EXPECT_GT(cases, tries / 20);  // placements whose second query certified the first's feature
  EXPECT_GT(same, cases / 2);
  EXPECT_LT(worst_depth, 1e-12);
  EXPECT_LT(worst_normal, 1e-12);
  EXPECT_LT(worst_point, 1e-12);
  EXPECT_LT(worst_gradient, 1e-5);
}

}  // namespace
}  // namespace polydem
