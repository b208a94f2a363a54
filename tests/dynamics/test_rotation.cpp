// Free rigid rotation by NO_SQUISH: conservation laws and the tennis-racket theorem.
#include <gtest/gtest.h>

#include <cmath>

#include "polydem/dynamics/rotation.hpp"
#include "polydem/dynamics/world.hpp"

using namespace polydem;

namespace {

double norm4(const Quat4& q) { return std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]); }

struct Free {
  Quat4 q{1, 0, 0, 0}, p{};
  Vec3 inertia;
  Vec3 l_world() const { return rotation_matrix(q) * body_angular_momentum(q, p); }
  double energy() const {
    const Vec3 l = body_angular_momentum(q, p);
    return 0.5 * (l[0] * l[0] / inertia[0] + l[1] * l[1] / inertia[1] + l[2] * l[2] / inertia[2]);
  }
};

}  // namespace

TEST(Rotation, ConjugateMomentumRoundTrip) {
  Quat4 q{0.3, -0.5, 0.7, 0.1};
  const double n = norm4(q);
  for (double& c : q) c /= n;
  const Vec3 l(1.5, -2.0, 0.25);
  const Vec3 back = body_angular_momentum(q, conjugate_momentum(q, l));
  EXPECT_NEAR((back - l).norm(), 0, 1e-14);
  // rotation_matrix agrees with Eigen's
  const Eigen::Quaterniond e(q[0], q[1], q[2], q[3]);
  EXPECT_NEAR((rotation_matrix(q) - e.toRotationMatrix()).norm(), 0, 1e-14);
}

// Asymmetric body, 1e5 steps: the world angular momentum is conserved to
// round-off (each sub-step is an exact rotation), |q| stays 1, and the energy
// error stays bounded (symplectic: no drift).
TEST(Rotation, FreeAsymmetricBodyConservesMomentumAndBoundsEnergy) {
  Free b;
  b.inertia = Vec3(1.0, 2.0, 3.5);
  const Vec3 omega0(0.4, 2.0, 0.9);
  b.p = conjugate_momentum(b.q, b.inertia.cwiseProduct(omega0));
  const Vec3 l0 = b.l_world();
  const double e0 = b.energy();
  const double h = 1e-3;
  double max_de = 0, max_dl = 0, max_dq = 0;
  for (int i = 0; i < 100000; ++i) {
    no_squish_free_rotation(b.q, b.p, b.inertia, h);
    if (i % 100 == 0) {
      max_de = std::max(max_de, std::abs(b.energy() - e0) / e0);
      max_dl = std::max(max_dl, (b.l_world() - l0).norm() / l0.norm());
      max_dq = std::max(max_dq, std::abs(norm4(b.q) - 1));
    }
  }
  EXPECT_LT(max_dl, 1e-11);
  EXPECT_LT(max_dq, 1e-12);
  // energy error of a second-order splitting: O((omega h)^2), bounded
  EXPECT_LT(max_de, 1e-4);
}

// Spin about each principal axis with a small perturbation: the intermediate
// axis flips (the body-frame momentum component changes sign), the others stay.
TEST(Rotation, IntermediateAxisIsUnstable) {
  for (int axis = 0; axis < 3; ++axis) {
    Free b;
    b.inertia = Vec3(1.0, 2.0, 3.0);
    Vec3 omega = Vec3::Constant(1e-3);
    omega[axis] = 5.0;
    b.p = conjugate_momentum(b.q, b.inertia.cwiseProduct(omega));
    const double l_axis0 = body_angular_momentum(b.q, b.p)[axis];
    double min_ratio = 1;
    for (int i = 0; i < 40000; ++i) {
      no_squish_free_rotation(b.q, b.p, b.inertia, 1e-3);
      min_ratio = std::min(min_ratio, body_angular_momentum(b.q, b.p)[axis] / l_axis0);
    }
    if (axis == 1) EXPECT_LT(min_ratio, -0.9) << "intermediate axis should flip";
    else EXPECT_GT(min_ratio, 0.99) << "axis " << axis << " should be stable";
  }
}

// The same through World (torque-free body stepped by step()).
TEST(Rotation, WorldFreeBodyKeepsAngularMomentum) {
  WorldSettings s;
  s.dt = 1e-3;
  World w(s);
  const auto b = w.add_sphere(1.0, {1.0, Vec3(1.0, 2.0, 3.5)}, Vec3::Zero());
  w.set_angular_velocity(b, Vec3(0.4, 2.0, 0.9));
  const Vec3 l0 = w.angular_momentum(b);
  w.reset_energy();
  w.step(20000);
  EXPECT_LT((w.angular_momentum(b) - l0).norm() / l0.norm(), 1e-11);
  EXPECT_LT(std::abs(w.energy().balance) / w.energy().kinetic(), 1e-4);
}

// A sphere's orientation enters no contact: with WorldSettings::sphere_orientation
// off (the default) it stays as placed, on it turns by omega t about omega's
// axis (closed form for a free sphere), and a sphere rolling and sliding over
// a rough plane moves bitwise alike either way.
TEST(Rotation, SphereOrientationIsTrackedOnlyWhenAskedAndChangesNothingElse) {
  const double r = 0.01;
  const Quat4 q0{std::cos(0.2), std::sin(0.2), 0, 0};  // 0.4 rad about x
  Quat4 placed{};  // q0 as set_orientation normalised it
  auto run = [&](bool track, bool on_plane, int steps) {
    WorldSettings s;
    s.sphere_orientation = track;
    s.laws.material.kn = 1e5;
    s.laws.material.friction = 0.3;
    s.laws.restitution = 0.5;
    s.gravity = on_plane ? Vec3(0, 0, -9.81) : Vec3::Zero();
    s.dt = 1e-5;
    World w(s);
    const auto b = w.add_sphere(r, World::sphere_mass(r, 2650), Vec3(0, 0, on_plane ? 0.99 * r : 0));
    w.set_orientation(b, q0);
    placed = w.orientation(b);
    w.set_velocity(b, Vec3(on_plane ? 0.3 : 0, 0, 0));
    w.set_angular_velocity(b, Vec3(0, 0, 10));
    if (on_plane) w.add_wall(Wall::plane(Vec3::Zero(), Vec3::UnitZ(), 0.3));
    w.step(steps);
    return w;
  };
  // free: 10 rad/s about z for 0.1 s turns it by 1 rad after q0
  const World off = run(false, false, 10000), on = run(true, false, 10000);
  EXPECT_EQ(off.orientation(0), placed);
  const Quat4 turn{std::cos(0.5), 0, 0, std::sin(0.5)};
  const Quat4 expect{turn[0] * q0[0] - turn[3] * q0[3], turn[0] * q0[1] - turn[3] * q0[2],
                     turn[0] * q0[2] + turn[3] * q0[1], turn[0] * q0[3] + turn[3] * q0[0]};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(on.orientation(0)[k], expect[k], 1e-12) << k;
  // rolling and sliding on a rough plane: the same motion, bit for bit
  const World roll_off = run(false, true, 20000), roll_on = run(true, true, 20000);
  EXPECT_EQ(roll_off.position(0), roll_on.position(0));
  EXPECT_EQ(roll_off.velocity(0), roll_on.velocity(0));
  EXPECT_EQ(roll_off.angular_velocity(0), roll_on.angular_velocity(0));
  EXPECT_GT(std::abs(roll_on.angular_velocity(0).y()), 1.0);  // it rolls
  EXPECT_NE(roll_on.orientation(0), placed);
  EXPECT_EQ(roll_off.orientation(0), placed);
}
