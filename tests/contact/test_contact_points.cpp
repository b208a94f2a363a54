// The contact-point table (contact_points.hpp) against closed forms: every
// pair of shape kinds gives the points of its exact geometry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "polydem/contact/contact_points.hpp"
#include "test_narrow_fixtures.hpp"

using namespace polydem;
using namespace polydem::testing;

namespace {

/// A table query with its own memory and scratch.
struct Query {
  NarrowphaseSettings narrowphase;
  ManifoldSettings manifold;
  ContactCache cache;
  ContactWorkspace ws;
  std::vector<ContactPoint> all;
  ConvexShape box = wall_box_shape();
  ContactQuery q;
  explicit Query(PointGeometry g) {
    q.geometry = g;
    q.narrowphase = &narrowphase, q.manifold = &manifold;
    q.cache = &cache, q.workspace = &ws, q.all_points = &all, q.wall_box = &box;
    q.volume.kn = 1e6;
  }
};

struct Body {
  Vec3 x = Vec3::Zero();
  Mat3 r = Mat3::Identity();
  ConvexShape shape;
  std::vector<ClumpMember> members;
  ContactSide side(ShapeKind kind, double radius) const {
    ContactSide s;
    s.kind = kind, s.centre = &x, s.rotation = &r, s.radius = radius;
    if (kind == ShapeKind::polyhedron) s.shape = &shape;
    if (kind == ShapeKind::clump) s.members = members.data(), s.member_count = static_cast<std::uint32_t>(members.size());
    return s;
  }
};

WallSolid floor_rectangle(double half) {
  WallSolid w;
  w.rectangle = true, w.half_u = w.half_v = half, w.thickness = 0.05;
  return w;
}

}  // namespace

TEST(ContactPoints, SphereSphereIsTheClosedForm) {
  Body a, b;
  b.x = Vec3(0.003, 0.004, 0.0);  // |d| = 5 mm
  Query q(PointGeometry::manifold);
  ContactPoints cp;
  pair_contact_points(a.side(ShapeKind::sphere, 0.003), b.side(ShapeKind::sphere, 0.0025), q.q, cp);
  ASSERT_EQ(cp.count, 1);
  EXPECT_NEAR(cp.depth, 0.0005, 1e-15);
  EXPECT_NEAR((cp.point[0].n - Vec3(0.6, 0.8, 0)).norm(), 0, 1e-15);
  // midway between the two surface points: a's at 3 mm, b's at 5 - 2.5 mm along the normal
  EXPECT_NEAR((cp.point[0].pos - 0.00275 * Vec3(0.6, 0.8, 0)).norm(), 0, 1e-15);
  EXPECT_FALSE(cp.shared);
  // apart: nothing
  b.x = Vec3(0.006, 0, 0);
  ContactPoints none;
  pair_contact_points(a.side(ShapeKind::sphere, 0.003), b.side(ShapeKind::sphere, 0.0025), q.q, none);
  EXPECT_EQ(none.count, 0);
}

// Either order of a pair gives the same depth and opposite normals.
TEST(ContactPoints, PolyhedronSphereInEitherOrder) {
  Body cube, ball;
  cube.shape = box_shape({0.01, 0.01, 0.01});
  ball.x = Vec3(0.0, 0.0, 0.014);  // 4 mm above the top face, radius 5 mm
  Query q(PointGeometry::manifold);
  ContactPoints ab, ba;
  const ContactSide c = cube.side(ShapeKind::polyhedron, cube.shape.bounding_radius);
  const ContactSide s = ball.side(ShapeKind::sphere, 0.005);
  pair_contact_points(c, s, q.q, ab);
  pair_contact_points(s, c, q.q, ba);
  ASSERT_EQ(ab.count, 1);
  ASSERT_EQ(ba.count, 1);
  EXPECT_NEAR(ab.depth, 0.001, 1e-15);
  EXPECT_NEAR(ba.depth, 0.001, 1e-15);
  EXPECT_NEAR((ab.point[0].n - Vec3::UnitZ()).norm(), 0, 1e-15);
  EXPECT_NEAR((ba.point[0].n + Vec3::UnitZ()).norm(), 0, 1e-15);
}

// A clump of six members in a row, tilted into a floor: six touch, the four
// deepest are kept (brute force over the members), with their member ids.
TEST(ContactPoints, ClumpKeepsItsDeepestFourMembers) {
  Body clump;
  for (int k = 0; k < 6; ++k) clump.members.push_back({Vec3(0.004 * (k - 2.5), 0, 0), 0.003});
  clump.r = Eigen::AngleAxisd(0.05, Vec3::UnitY()).toRotationMatrix();
  clump.x = Vec3(0, 0, 0.0025);
  const WallSolid w = floor_rectangle(0.1);
  Query q(PointGeometry::manifold);
  ContactPoints cp;
  wall_contact_points(w, clump.side(ShapeKind::clump, 0.014), q.q, cp);
  std::vector<std::pair<double, int>> depth;
  for (int k = 0; k < 6; ++k) {
    const Vec3 c = clump.x + clump.r * clump.members[static_cast<std::size_t>(k)].centre;
    depth.push_back({0.003 - c.z(), k});
  }
  std::sort(depth.rbegin(), depth.rend());
  ASSERT_GT(depth[5].first, 0);  // all six touch
  ASSERT_EQ(cp.count, 4);
  std::vector<int> kept;
  for (int i = 0; i < 4; ++i) kept.push_back(static_cast<int>(cp.point[i].feature));
  std::sort(kept.begin(), kept.end());
  std::vector<int> want;
  for (int i = 0; i < 4; ++i) want.push_back(depth[static_cast<std::size_t>(i)].second);
  std::sort(want.begin(), want.end());
  EXPECT_EQ(kept, want);
  EXPECT_NEAR(cp.depth, depth[0].first, 1e-15);
}

// A sphere over a rectangle's edge meets the edge of its solid: the closest
// point of the box, with the normal from the edge to the centre.
TEST(ContactPoints, SphereMeetsTheEdgeOfARectangleSolid) {
  Body ball;
  const WallSolid w = floor_rectangle(0.05);
  ball.x = Vec3(0.05 + 0.003, 0, 0.004);  // 5 mm from the edge (x = 0.05, z = 0)
  Query q(PointGeometry::manifold);
  ContactPoints cp;
  wall_contact_points(w, ball.side(ShapeKind::sphere, 0.006), q.q, cp);
  ASSERT_EQ(cp.count, 1);
  EXPECT_NEAR(cp.depth, 0.001, 1e-15);
  EXPECT_NEAR((cp.point[0].n - Vec3(0.6, 0, 0.8)).norm(), 0, 1e-15);
  EXPECT_NEAR((cp.point[0].pos - Vec3(0.05, 0, 0)).norm(), 0, 1e-15);
}

// A cube level on a rectangle, over its face: the four corners below it, at
// their depths, sharing one energy; with the point law, their centre.
TEST(ContactPoints, CubeOnARectangleGivesItsCornersOrTheirCentre) {
  Body cube;
  cube.shape = box_shape({0.01, 0.01, 0.01});
  cube.x = Vec3(0.002, -0.001, 0.0098);
  const WallSolid w = floor_rectangle(0.1);
  const ContactSide side = cube.side(ShapeKind::polyhedron, cube.shape.bounding_radius);
  Query man(PointGeometry::manifold);
  ContactPoints cp;
  wall_contact_points(w, side, man.q, cp);
  ASSERT_EQ(cp.count, 4);
  EXPECT_TRUE(cp.shared);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(cp.point[i].depth, 0.0002, 1e-15);
    EXPECT_NEAR(std::abs(cp.point[i].pos.x() - 0.002), 0.01, 1e-15);
    EXPECT_NEAR(std::abs(cp.point[i].pos.y() + 0.001), 0.01, 1e-15);
  }
  Query pt(PointGeometry::witness);
  ContactPoints one;
  wall_contact_points(w, side, pt.q, one);
  ASSERT_EQ(one.count, 1);
  EXPECT_NEAR((one.point[0].pos - Vec3(0.002, -0.001, -0.0002)).norm(), 0, 1e-15);
  EXPECT_NEAR(one.depth, 0.0002, 1e-15);
}

// Slid along a rectangle towards its end, a tilted cube meets the face's
// half-space while its bounding sphere is over the face and the box solid
// (the body-body path) once it is near the edge: both give the exact depth of
// its lowest vertex, 0.2 mm, so the switch between them is no jump. Past the
// edge the depth falls monotonically to zero.
TEST(ContactPoints, CubeSlidPastTheEndOfARectangleLosesItsDepthContinuously) {
  Body cube;
  cube.shape = box_shape({0.01, 0.01, 0.01});
  cube.r = (Eigen::AngleAxisd(0.3, Vec3::UnitY()) * Eigen::AngleAxisd(0.2, Vec3::UnitX())).toRotationMatrix();
  const WallSolid w = floor_rectangle(0.05);
  const double R = cube.shape.bounding_radius;
  // the lowest vertex, world offset from the centre
  Vec3 lw = cube.r * cube.shape.vertices[0];
  for (const Vec3& p : cube.shape.vertices)
    if ((cube.r * p).z() < lw.z()) lw = cube.r * p;
  bool face_path = false, box_path = false;
  double prev = 1;
  for (int k = 0; k <= 60; ++k) {
    const double u = 0.030 + 0.0005 * k;  // the lowest vertex's x
    cube.x = Vec3(u - lw.x(), -lw.y(), -lw.z() - 0.0002);
    Query q(PointGeometry::manifold);
    ContactPoints cp;
    wall_contact_points(w, cube.side(ShapeKind::polyhedron, R), q.q, cp);
    if (u < 0.05 - 1e-9) {
      (std::abs(cube.x.x()) + R <= w.half_u ? face_path : box_path) = true;
      ASSERT_GE(cp.count, 1) << u;
      EXPECT_NEAR(cp.depth, 0.0002, 1e-12) << u;
    } else {
      EXPECT_LE(cp.depth, prev + 1e-12) << u;
    }
    prev = cp.depth;
  }
  EXPECT_TRUE(face_path);
  EXPECT_TRUE(box_path);
  EXPECT_EQ(prev, 0);  // 15 mm past the edge: nothing left
}
