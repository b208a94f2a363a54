// Exact mass properties against closed forms, and their invariance under
// rigid motions of the input.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "polydem/geometry/exact_polyhedron.hpp"

using namespace polydem;

namespace {

std::vector<Vec3> box_points(double a, double b, double c) {
  std::vector<Vec3> p;
  for (int i = 0; i < 8; ++i) p.emplace_back((i & 1 ? a : 0.0), (i & 2 ? b : 0.0), (i & 4 ? c : 0.0));
  return p;
}

std::vector<Vec3> transformed(const std::vector<Vec3>& pts, const Mat3& R, const Vec3& t) {
  std::vector<Vec3> out;
  for (const Vec3& p : pts) out.push_back(R * p + t);
  return out;
}

}  // namespace

TEST(MassProperties, CuboidMatchesClosedForm) {
  const double a = 2.0, b = 3.0, c = 5.0;
  const ExactPolyhedron box = ExactPolyhedron::hull(box_points(a, b, c));
  EXPECT_EQ(box.face_count(), 6u) << "coplanar hull triangles must merge into quads";
  EXPECT_EQ(box.vertex_count(), 8u);
  const MassProperties m = box.mass_properties();
  EXPECT_EQ(m.volume, a * b * c);  // exact: dyadic inputs, exact arithmetic
  EXPECT_EQ(m.centroid, Vec3(a / 2, b / 2, c / 2));
  const double V = a * b * c;
  EXPECT_DOUBLE_EQ(m.inertia(0, 0), V * (b * b + c * c) / 12);
  EXPECT_DOUBLE_EQ(m.inertia(1, 1), V * (a * a + c * c) / 12);
  EXPECT_DOUBLE_EQ(m.inertia(2, 2), V * (a * a + b * b) / 12);
  EXPECT_EQ(m.inertia(0, 1), 0.0);
  EXPECT_EQ(m.inertia(1, 2), 0.0);
  EXPECT_EQ(m.inertia(0, 2), 0.0);
}

TEST(MassProperties, RegularTetrahedronMatchesClosedForm) {
  // Regular tetrahedron with edge 2 sqrt(2) from alternate cube corners.
  const std::vector<Vec3> p = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  const MassProperties m = ExactPolyhedron::hull(p).mass_properties();
  const double a = 2 * std::sqrt(2.0);
  const double V = a * a * a / (6 * std::sqrt(2.0));
  EXPECT_NEAR(m.volume, V, 1e-15 * V);
  EXPECT_NEAR(m.centroid.norm(), 0.0, 1e-15);
  // Isotropic inertia: I = m a^2 / 20 per axis (unit density: V a^2 / 20).
  const double I = V * a * a / 20;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(m.inertia(i, i), I, 1e-14 * I);
  EXPECT_NEAR(m.inertia(0, 1), 0.0, 1e-15);
}

TEST(MassProperties, RightTriangularTetrahedronCorner) {
  // Corner tetrahedron (0, a e_x, b e_y, c e_z): V = abc/6, centroid (a,b,c)/4,
  // central product of inertia I_xy = +V a b / 80 (sign: I = tr(C) - C).
  const double a = 1.0, b = 2.0, c = 3.0;
  const std::vector<Vec3> p = {{0, 0, 0}, {a, 0, 0}, {0, b, 0}, {0, 0, c}};
  const MassProperties m = ExactPolyhedron::hull(p).mass_properties();
  const double V = a * b * c / 6;
  EXPECT_DOUBLE_EQ(m.volume, V);
  EXPECT_DOUBLE_EQ(m.centroid.x(), a / 4);
  EXPECT_DOUBLE_EQ(m.centroid.z(), c / 4);
  EXPECT_DOUBLE_EQ(m.inertia(0, 0), 3.0 * V / 80 * (b * b + c * c));
  EXPECT_DOUBLE_EQ(m.inertia(0, 1), V * a * b / 80);
}

TEST(MassProperties, RegularPrismMatchesClosedForm) {
  // Regular n-gon prism of circumradius r and height h.
  const int n = 6;
  const double r = 1.5, h = 4.0;
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * i / n;
    p.emplace_back(r * std::cos(t), r * std::sin(t), 0.0);
    p.emplace_back(r * std::cos(t), r * std::sin(t), h);
  }
  const ExactPolyhedron prism = ExactPolyhedron::hull(p);
  EXPECT_EQ(prism.face_count(), static_cast<std::size_t>(n + 2));
  const MassProperties m = prism.mass_properties();
  const double A = 0.5 * n * r * r * std::sin(2 * std::numbers::pi / n);
  const double V = A * h;
  EXPECT_NEAR(m.volume, V, 1e-14 * V);
  // Regular n-gon of circumradius r: polar moment J = A r^2 (1 + 2 cos^2(pi/n)) / 6,
  // in-plane moments J / 2 each; the prism adds h^2 / 12 about in-plane axes.
  const double Iz = V * r * r * (1 + 2 * std::pow(std::cos(std::numbers::pi / n), 2)) / 6;
  const double Ix = V * (r * r * (1 + 2 * std::pow(std::cos(std::numbers::pi / n), 2)) / 12 + h * h / 12);
  EXPECT_NEAR(m.inertia(2, 2), Iz, 1e-13 * Iz);
  EXPECT_NEAR(m.inertia(0, 0), Ix, 1e-13 * Ix);
  EXPECT_NEAR(m.inertia(1, 1), Ix, 1e-13 * Ix);
  EXPECT_NEAR(m.centroid.z(), h / 2, 1e-15);
}

TEST(MassProperties, InvariantUnderRigidMotion) {
  const std::vector<Vec3> base = {{0, 0, 0}, {1.3, 0.1, 0}, {0.2, 0.9, 0.1}, {0.1, 0.2, 1.7},
                                  {0.8, 0.7, 0.9}, {1.1, 0.9, 0.3}, {0.4, 0.1, 1.2}};
  const MassProperties m0 = ExactPolyhedron::hull(base).mass_properties();
  for (int trial = 0; trial < 5; ++trial) {
    const Mat3 R = Eigen::AngleAxisd(0.7 + trial, Vec3(1, 2 - trial, 3).normalized()).toRotationMatrix();
    const Vec3 t(10.0 * trial - 3, -7.5, 0.25 * trial);
    const MassProperties m = ExactPolyhedron::hull(transformed(base, R, t)).mass_properties();
    EXPECT_NEAR(m.volume, m0.volume, 1e-14 * m0.volume);
    EXPECT_LT((m.centroid - (R * m0.centroid + t)).norm(), 1e-13 * (1 + t.norm()));
    const Mat3 expected = R * m0.inertia * R.transpose();
    EXPECT_LT((m.inertia - expected).norm(), 1e-13 * m0.inertia.norm());
    EXPECT_LT((m.principal_moments - m0.principal_moments).norm(), 1e-13 * m0.principal_moments.norm());
  }
}

TEST(MassProperties, ScalingIsExact) {
  const MassProperties m1 = ExactPolyhedron::hull(box_points(1, 2, 3)).mass_properties(0.5);
  EXPECT_EQ(m1.volume, 0.75);
  EXPECT_EQ(m1.centroid, Vec3(0.25, 0.5, 0.75));
  EXPECT_DOUBLE_EQ(m1.inertia(2, 2), 0.75 * (0.25 + 1.0) / 12);
}

TEST(MassProperties, DoublePrecisionVersionAgreesWithExact) {
  const std::vector<Vec3> p = {{0, 0, 0}, {1.3, 0.1, 0}, {0.2, 0.9, 0.1}, {0.1, 0.2, 1.7}, {0.8, 0.7, 0.9}};
  const ExactPolyhedron e = ExactPolyhedron::hull(p);
  const MassProperties me = e.mass_properties();
  const ConvexShape s = ConvexShape::from_points(p);
  const MassProperties md = mass_properties(s);
  EXPECT_NEAR(md.volume, me.volume, 1e-14);
  EXPECT_LT((md.inertia - me.inertia).norm(), 1e-14);
}

TEST(ExactPolyhedron, RejectsDegenerateAndOpenInput) {
  const std::vector<Vec3> flat = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.5, 0}};
  EXPECT_THROW(ExactPolyhedron::hull(flat), std::invalid_argument);
  // A flat hexagon: CGAL returns an open triangulated polygon with 4 faces.
  std::vector<Vec3> hexagon;
  for (int i = 0; i < 6; ++i) hexagon.emplace_back(std::cos(i * 1.0471975511965976), std::sin(i * 1.0471975511965976), 0.0);
  EXPECT_THROW(ExactPolyhedron::hull(hexagon), std::invalid_argument);
  EXPECT_THROW(ConvexShape::from_points(hexagon), std::invalid_argument);
  const std::vector<Vec3> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::vector<std::vector<int>> open = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}};
  EXPECT_THROW(ExactPolyhedron::from_faces(v, open), std::invalid_argument);
  const std::vector<std::vector<int>> inward = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  EXPECT_THROW(ExactPolyhedron::from_faces(v, inward), std::invalid_argument);
  const std::vector<std::vector<int>> good = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  EXPECT_NO_THROW(ExactPolyhedron::from_faces(v, good));
}
