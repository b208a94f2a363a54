// Clumps (rigid unions of spheres) against closed forms: a tilted two-sphere
// clump striking a wall with one member is a rigid body hit at a lever arm,
// m_eff = 1 / (1/m + l^2 / I) (l the horizontal lever arm, I the moment about
// the axis normal to the plane of motion); a clump-clump collision conserves
// momentum and angular momentum.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dyn_fixtures.hpp"

using namespace polydem;

namespace {

// Two spheres of radius r at +-L on the body x axis (L > r: they do not
// overlap), mass and principal moments in closed form.
struct Dumbbell {
  double r = 0.01, L = 0.015;
  std::vector<ClumpMember> members() const { return {{Vec3(-L, 0, 0), r}, {Vec3(L, 0, 0), r}}; }
  BodyMass mass(double rho) const {
    const double ms = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const double is = 0.4 * ms * r * r;
    return {2 * ms, Vec3(2 * is, 2 * is + 2 * ms * L * L, 2 * is + 2 * ms * L * L)};
  }
};

Quat4 about_y(double phi) { return {std::cos(phi / 2), 0, std::sin(phi / 2), 0}; }

}  // namespace

TEST(Clump, TiltedDumbbellOnWallMatchesRigidImpulse) {
  const Dumbbell d;
  WorldSettings s;
  s.laws.material.kn = 1e5;
  s.laws.material.friction = 0;
  s.dt = 2e-6;
  World w(s);
  const double phi = std::numbers::pi / 4;  // +x member lowest
  const BodyMass m = d.mass(2650);
  const auto b = w.add_clump(d.members(), m, Vec3(0, 0, d.L * std::sin(phi) + d.r + 1e-6), about_y(phi));
  w.add_wall(Wall::plane(Vec3::Zero(), Vec3::UnitZ()));
  const double v0 = 0.02;
  w.set_velocity(b, Vec3(0, 0, -v0));
  w.reset_energy();
  const double ke0 = w.energy().kinetic();
  std::vector<ContactRecord> rec;
  bool started = false;
  std::int64_t first = 0, last = 0;
  for (int i = 0; i < 100000; ++i) {
    w.step();
    w.contacts(rec);
    const bool t = !rec.empty();
    if (t && !started) started = true, first = w.step_count();
    if (started && !t) {
      last = w.step_count();
      break;
    }
  }
  ASSERT_GT(last, first);
  const double lever = d.L * std::cos(phi);
  const double iy = m.inertia.y();
  const double meff = 1 / (1 / m.mass + lever * lever / iy);
  const double t_expected = std::numbers::pi * std::sqrt(meff / s.laws.material.kn);
  EXPECT_NEAR((last - first) * s.dt, t_expected, 3 * s.dt + 5e-3 * t_expected);
  // e = 1: impulse J = 2 m_eff v0 at the contact point (lever, 0, .) from the centre
  const double j = 2 * meff * v0;
  EXPECT_NEAR(w.velocity(b).z(), -v0 + j / m.mass, 5e-3 * v0);
  EXPECT_NEAR(w.angular_velocity(b).y(), -lever * j / iy, 5e-3 * lever * j / iy);
  EXPECT_NEAR(w.angular_velocity(b).x(), 0, 1e-12);
  EXPECT_NEAR(w.angular_velocity(b).z(), 0, 1e-12);
  // undamped, frictionless: kinetic energy (translation + rotation) restored
  EXPECT_NEAR(w.energy().kinetic(), ke0, 1e-4 * ke0);
  EXPECT_NEAR(w.energy().balance, 0, 1e-4 * ke0);
}

TEST(Clump, ClumpClumpCollisionConservesMomentum) {
  const Dumbbell d;
  WorldSettings s;
  s.laws.material.kn = 1e5;
  s.laws.material.friction = 0.4;
  s.laws.restitution = 0.5;
  s.dt = 2e-6;
  World w(s);
  const BodyMass m = d.mass(2650);
  const auto a = w.add_clump(d.members(), m, Vec3(-0.021, 0.004, 0), about_y(0.3));
  const auto b = w.add_clump(d.members(), m, Vec3(0.021, -0.006, 0.003), {0.8, 0.1, 0.3, 0.5});
  w.set_velocity(a, Vec3(0.3, 0, 0));
  w.set_velocity(b, Vec3(-0.3, 0.05, 0));
  w.set_angular_velocity(b, Vec3(0, 0, 5));
  w.reset_energy();
  const double ke0 = w.energy().kinetic();
  auto mom = [&] { return Vec3(m.mass * (w.velocity(a) + w.velocity(b))); };
  auto ang = [&] {
    Vec3 l = Vec3::Zero();
    for (auto k : {a, b}) l += w.angular_momentum(k) + m.mass * w.position(k).cross(w.velocity(k));
    return l;
  };
  const Vec3 p0 = mom(), l0 = ang();
  std::size_t touching_steps = 0;
  for (int i = 0; i < 20000; ++i) {
    w.step();
    touching_steps += w.contact_count() > 0;
  }
  ASSERT_GT(touching_steps, 100u);
  EXPECT_LT((mom() - p0).norm(), 1e-13);
  EXPECT_LT((ang() - l0).norm(), 1e-10 * l0.norm());
  // friction and damping losses close the balance
  EXPECT_GT(w.energy().dissipated(), 0.01 * ke0);
  // O(dt) from the dashpot's half-step velocity (measured 1.1e-3 at dt = 2 us)
  EXPECT_LT(std::abs(w.energy().balance), 3e-3 * ke0);
}

// A dumbbell dropped flat (axis horizontal) on a frictionless plane with e = 1
// and no gravity: both members touch at once, two springs kn in parallel on
// the total mass m, so the contact lasts pi sqrt(m / (2 kn)), the deepest
// member overlap is v0 sqrt(m / (2 kn)), the body rebounds at +v0 without
// spinning and the kinetic energy is restored.
TEST(Clump, FlatDumbbellOnWallIsTwoSpringsInParallel) {
  const Dumbbell d;
  WorldSettings s;
  s.laws.material.kn = 1e5;
  s.laws.material.friction = 0;
  s.dt = 2e-6;
  World w(s);
  const BodyMass m = d.mass(2650);
  const auto b = w.add_clump(d.members(), m, Vec3(0, 0, d.r + 1e-6), {1, 0, 0, 0});
  w.add_wall(Wall::plane(Vec3::Zero(), Vec3::UnitZ()));
  const double v0 = 0.02;
  w.set_velocity(b, Vec3(0, 0, -v0));
  w.reset_energy();
  const double ke0 = w.energy().kinetic();
  std::vector<ContactRecord> rec;
  bool started = false;
  std::int64_t first = 0, last = 0;
  double max_depth = 0;
  std::size_t max_points = 0;
  for (int i = 0; i < 100000; ++i) {
    w.step();
    w.contacts(rec);
    for (const ContactRecord& c : rec) max_depth = std::max(max_depth, c.depth);
    max_points = std::max(max_points, rec.size());
    const bool t = !rec.empty();
    if (t && !started) started = true, first = w.step_count();
    if (started && !t) {
      last = w.step_count();
      break;
    }
  }
  ASSERT_GT(last, first);
  EXPECT_EQ(max_points, 2u) << "both members touch";
  const double omega0 = std::sqrt(2 * s.laws.material.kn / m.mass);
  const double t_expected = std::numbers::pi / omega0;
  EXPECT_NEAR((last - first) * s.dt, t_expected, 3 * s.dt + 5e-3 * t_expected);
  EXPECT_NEAR(max_depth, v0 / omega0, 5e-3 * v0 / omega0);
  EXPECT_NEAR(w.velocity(b).z(), v0, 5e-3 * v0);
  EXPECT_LT(w.angular_velocity(b).norm() * d.L, 1e-9 * v0);
  EXPECT_NEAR(w.energy().kinetic(), ke0, 1e-4 * ke0);
  EXPECT_NEAR(w.energy().balance, 0, 1e-4 * ke0);
}

// Spheres take a direct path through the law (dynamics/contact_forces.cpp:
// sphere_pair, sphere_wall_slot); one-member clumps of the same spheres go
// through the contact table (spheres_spheres, spheres_wall) and the general
// law. A member at the clump's centre is the sphere itself, so the two worlds
// must move alike: five spheres of 5-12 mm, spun and dropped into a box of
// four planes 32 mm apart with a 3 mm step in its floor (a rectangle whose
// edge they roll over), with friction, dashpot and local damping, for 40,000
// steps (they pile, touch each other in hundreds of steps and slide). Any
// difference between the two paths' contact points, springs or energy books
// shows here.
TEST(Clump, OneMemberClumpsMoveAsTheSpheresOfTheDirectPath) {
  WorldSettings s;
  s.gravity = Vec3(0, 0, -9.81), s.dt = 1e-5;
  LawSettings& law = s.laws;
  law.material.kn = 2e5, law.material.friction = 0.4;
  law.restitution = 0.6, law.local_damping = 0.05;
  const double rho = 2650;
  const std::vector<double> r = {0.010, 0.007, 0.012, 0.005, 0.009};
  const std::vector<Vec3> x0 = {Vec3(0.004, 0, 0.03), Vec3(0.005, 0.005, 0.055), Vec3(-0.004, -0.004, 0.08),
                                Vec3(0.004, -0.005, 0.1), Vec3(-0.005, 0.006, 0.12)};
  auto build = [&](bool clumps) {
    World w(s);
    for (std::size_t i = 0; i < r.size(); ++i) {
      const BodyMass m = World::sphere_mass(r[i], rho);
      if (clumps) {
        const ClumpMember member{Vec3::Zero(), r[i]};
        w.add_clump(std::span<const ClumpMember>(&member, 1), m, x0[i]);
      } else {
        w.add_sphere(r[i], m, x0[i]);
      }
      w.set_velocity(static_cast<std::uint32_t>(i), Vec3(0.2 * std::cos(i), 0.15 * std::sin(2.0 * i), -0.1));
      w.set_angular_velocity(static_cast<std::uint32_t>(i), Vec3(3.0 - i, 2.0 * i, -1.5));
    }
    // a box 32 mm wide, and in it a step: a rectangle 3 mm high over x < 0
    w.add_wall(Wall::plane(Vec3::Zero(), Vec3::UnitZ(), 0.3));
    for (const Vec3& n : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0)})
      w.add_wall(Wall::plane(-0.016 * n, n, 0.3));
    w.add_wall(Wall::rectangle(Vec3(-0.008, 0, 0.003), Vec3::UnitZ(), Vec3::UnitX(), 0.008, 0.016, 0.3));
    w.reset_energy();
    return w;
  };
  World ws = build(false), wc = build(true);
  std::vector<ContactRecord> rec;
  std::size_t pair_steps = 0, wall_steps = 0, sliding_steps = 0;
  for (int step = 1; step <= 40000; ++step) {
    ws.step();
    wc.step();
    if (step % 100 == 0) {
      ws.contacts(rec);
      for (const ContactRecord& c : rec) (c.wall ? wall_steps : pair_steps) += 1, sliding_steps += c.sliding;
    }
    if (step % 4000 != 0) continue;
    for (std::uint32_t b = 0; b < r.size(); ++b) {
      SCOPED_TRACE("step " + std::to_string(step) + ", body " + std::to_string(b));
      EXPECT_LT((ws.position(b) - wc.position(b)).norm(), 1e-12);
      EXPECT_LT((ws.velocity(b) - wc.velocity(b)).norm(), 1e-10);
      EXPECT_LT((ws.angular_velocity(b) - wc.angular_velocity(b)).norm(), 1e-8);
    }
    const EnergyTerms es = ws.energy(), ec = wc.energy();
    const double scale = 1e-12 + 1e-10 * es.kinetic();
    EXPECT_NEAR(es.kinetic(), ec.kinetic(), scale);
    EXPECT_NEAR(es.elastic(), ec.elastic(), scale);
    EXPECT_NEAR(es.friction_dissipated, ec.friction_dissipated, 1e-12 + 1e-10 * es.friction_dissipated);
    EXPECT_NEAR(es.viscous_dissipated, ec.viscous_dissipated, 1e-12 + 1e-10 * es.viscous_dissipated);
    EXPECT_NEAR(es.balance, ec.balance, scale);
  }
  // the spheres met each other and the walls, and slid
  EXPECT_GT(pair_steps, 20u);
  EXPECT_GT(wall_steps, 20u);
  EXPECT_GT(sliding_steps, 0u);
  EXPECT_GT(ws.energy().friction_dissipated, 0);
}
