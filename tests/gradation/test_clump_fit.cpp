// Greedy inscribed-sphere clumps against shapes whose inscribed spheres are known.
#include <gtest/gtest.h>

#include "polydem/gradation/clump_fit.hpp"

using namespace polydem;

namespace {

ConvexShape box(double a, double b, double c) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1 ? a : -a, i & 2 ? b : -b, i & 4 ? c : -c);
  return ConvexShape::from_points(pts);
}

}  // namespace

TEST(ClumpFit, CubeFirstSphereIsTheInscribedSphere) {
  // Odd grid: the centre is a sample point; the inscribed sphere has radius 1.
  const ClumpFit f = fit_clump(box(1, 1, 1), 1, 21);
  ASSERT_EQ(f.spheres.size(), 1u);
  EXPECT_NEAR(f.spheres[0].radius, 1.0, 1e-12);
  EXPECT_NEAR(f.spheres[0].centre.norm(), 0.0, 1e-12);
  // A ball fills pi/6 of the cube.
  EXPECT_NEAR(f.coverage, 3.14159265 / 6, 0.02);
}

TEST(ClumpFit, SpheresStayInsideAndCoverageGrows) {
  const ConvexShape s = box(3, 1, 0.5);
  double last = 0;
  for (int n : {1, 2, 4, 8}) {
    const ClumpFit f = fit_clump(s, n);
    EXPECT_EQ(f.spheres.size(), static_cast<std::size_t>(n));
    for (const ClumpSphere& m : f.spheres) {
      EXPECT_LE(m.radius, 0.5 + 1e-12);
      for (const Plane& p : s.face_planes) EXPECT_LE(p.signed_distance(m.centre) + m.radius, 1e-12);
    }
    EXPECT_GE(f.coverage, last);
    last = f.coverage;
  }
  // Spheres of radius <= 0.5 in a 6 x 2 x 1 box: 8 of them fill at most
  // 8 (4/3 pi 0.125) / 12 = 0.349 of it.
  EXPECT_GT(last, 0.25);
  EXPECT_LE(last, 0.35);
  EXPECT_THROW(fit_clump(s, 0), std::invalid_argument);
}
