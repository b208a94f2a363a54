// Shape descriptors against shapes whose answers are known in closed form.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "polydem/geometry/cut_particle.hpp"
#include "polydem/geometry/descriptors.hpp"

using namespace polydem;

namespace {

ConvexShape box(double a, double b, double c, const Mat3& R = Mat3::Identity()) {
  std::vector<Vec3> p;
  for (int i = 0; i < 8; ++i) p.push_back(R * Vec3((i & 1 ? a : -a) / 2, (i & 2 ? b : -b) / 2, (i & 4 ? c : -c) / 2));
  return ConvexShape::from_points(p);
}

const Mat3 kTilt = Eigen::AngleAxisd(0.61, Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();

}  // namespace

TEST(Descriptors, BoxDimensionsOfARotatedBox) {
  const ConvexShape s = box(3.0, 2.0, 0.5, kTilt);
  const BoxDimensions d = bounding_box_dimensions(s);
  EXPECT_NEAR(d.long_dim, 3.0, 1e-12);
  EXPECT_NEAR(d.intermediate_dim, 2.0, 1e-12);
  EXPECT_NEAR(d.short_dim, 0.5, 1e-12);
  EXPECT_NEAR(std::abs(d.axes.col(0).dot(kTilt.col(0))), 1.0, 1e-12);
}

TEST(Descriptors, SieveSizeOfABox) {
  // A box a >= b >= c passes end first; its b x c cross-section fits a square
  // of side b, or of side (b + c) / sqrt(2) turned by 45 degrees in the hole.
  const double b = 2.0, c = 0.5;
  const double expected = std::min(b, (b + c) / std::sqrt(2.0));
  const ConvexShape s = box(3.0, b, c, kTilt);
  const double sieve = sieve_size(s);
  EXPECT_GE(sieve, expected * (1 - 1e-9));
  EXPECT_NEAR(sieve, expected, 2e-4 * expected);
  const ConvexShape cube = box(1.0, 1.0, 1.0, kTilt);
  EXPECT_NEAR(sieve_size(cube), 1.0, 2e-4);
}

TEST(Descriptors, FlatPlatePassesDiagonally) {
  // A 2 x 2 x 0.1 plate passes edge first along the hole's diagonal:
  // side (2 + 0.1) / sqrt(2), well below its own side 2.
  const ConvexShape s = box(2.0, 2.0, 0.1, kTilt);
  const double expected = 2.1 / std::sqrt(2.0);
  EXPECT_GE(sieve_size(s), expected * (1 - 1e-9));
  EXPECT_NEAR(sieve_size(s), expected, 2e-4 * expected);
}

TEST(Descriptors, SphereLikeParticle) {
  const SphereSpec spec{SphereTessellation::icosphere, 3, SphereFit::inscribed};
  const ConvexShape s = ConvexShape::from_points(sphere_points(spec, 1.0));
  const ShapeDescriptors d = describe(s, s.volume());
  // An inscribed 642-vertex icosphere: volume and area within ~1 % of the ball.
  EXPECT_NEAR(d.equivalent_diameter, 2.0, 0.02);
  EXPECT_GT(d.sphericity, 0.99);
  EXPECT_LE(d.sphericity, 1.0);
  EXPECT_NEAR(d.sieve_size, 2.0, 0.03);  // a ball passes a square hole of side 2R
  EXPECT_EQ(d.zingg, ZinggClass::equant);
  EXPECT_FALSE(d.needle);
  EXPECT_FALSE(d.flaky);
}

TEST(Descriptors, ZinggClassesAndNeedleFlaky) {
  EXPECT_EQ(zingg_class(bounding_box_dimensions(box(1, 0.9, 0.8))), ZinggClass::equant);
  EXPECT_EQ(zingg_class(bounding_box_dimensions(box(1, 0.9, 0.3))), ZinggClass::oblate);
  EXPECT_EQ(zingg_class(bounding_box_dimensions(box(1, 0.3, 0.25))), ZinggClass::prolate);
  EXPECT_EQ(zingg_class(bounding_box_dimensions(box(1, 0.5, 0.2))), ZinggClass::bladed);
  // GB/T 14685: needle if L > 2.4 d_ref, flaky if S < 0.4 d_ref.
  ShapeDescriptors d = describe(box(5.0, 1.0, 0.3), 1.5);
  classify_needle_flaky(d, 2.0);
  EXPECT_TRUE(d.needle);
  EXPECT_TRUE(d.flaky);
  classify_needle_flaky(d, 2.1);
  EXPECT_FALSE(d.needle);  // 5.0 < 2.4 * 2.1
}

TEST(Descriptors, SphericityOfCubeIsClosedForm) {
  const ConvexShape cube = box(1, 1, 1);
  const ShapeDescriptors d = describe(cube, 1.0);
  EXPECT_NEAR(d.sphericity, std::cbrt(std::numbers::pi) * std::pow(6.0, 2.0 / 3.0) / 6.0, 1e-12);
  EXPECT_NEAR(d.surface_area, 6.0, 1e-12);
}
