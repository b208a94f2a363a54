// Energy of the contact laws, against conservation alone (no integrator):
//
// - Loop work: the normal force and torque of a contact, evaluated at poses
//   along a closed loop (translation x tilt x twist) with refresh_forces(),
//   do no net work when they are the gradient of an energy. The trapezoid
//   rule on a smooth periodic integrand converges exponentially, so the
//   discrete loop integral is the exact one to rounding; along a quarter of the loop
//   (Simpson) the work equals the drop of the law's reported energy.
//   Face-face (with clip points of every kind: incident vertices, incident
//   edges crossing reference sides, reference corners inside the incident
//   face), edge-face and vertex-face, for every law, the point set fixed
//   along the loop (checked).
// - Walls are solids: a polyhedron pushed down across the gap edge of two
//   offset walls (the shear box's shear plane) meets the lower wall's edge
//   continuously: its force changes per step by no more than the law's
//   stiffness times the depth change; a pebble thrown at every wall of a box,
//   edges and corners included, never passes it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "../sanitized.hpp"
#include "dyn_fixtures.hpp"
#include "polydem/dynamics/world.hpp"
#include "polydem/util/random.hpp"

namespace polydem {
namespace {

constexpr double kPi = std::numbers::pi;

Quat4 axis_angle(const Vec3& axis, double angle) {
  const Vec3 a = axis.normalized() * std::sin(angle / 2);
  return {std::cos(angle / 2), a.x(), a.y(), a.z()};
}
Eigen::Quaterniond eq(const Quat4& q) { return {q[0], q[1], q[2], q[3]}; }
Quat4 qa(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

// Settings of the conservation tests: the law alone, kn 1e5, frictionless, undamped.
WorldSettings elastic_settings(ContactLaw law) {
  WorldSettings s;
  s.laws.law = law;
  s.laws.material.kn = 1e5;
  s.laws.material.friction = 0;
  s.laws.restitution = 1;
  return s;
}

struct Loop {
  Vec3 x0;                 // B's centre at t = 0
  Eigen::Quaterniond q0;   // B's orientation at t = 0
  double ax, az, tilt, twist;  // amplitudes: x and z translation [m], tilt about y, twist about z [rad]
};

// Pose of B at t and its velocity and angular velocity (world) along the loop.
struct PathPoint {
  Vec3 x, v, w;
  Eigen::Quaterniond q;
};
PathPoint path(const Loop& l, double t) {
  PathPoint p;
  const double phi = l.tilt * std::sin(t), psi = l.twist * std::sin(t + kPi / 3);
  const double dphi = l.tilt * std::cos(t), dpsi = l.twist * std::cos(t + kPi / 3);
  p.x = l.x0 + Vec3(l.ax * std::cos(t) - l.ax, 0, l.az * std::sin(2 * t));
  p.v = Vec3(-l.ax * std::sin(t), 0, 2 * l.az * std::cos(2 * t));
  const Eigen::Quaterniond rz(Eigen::AngleAxisd(psi, Vec3::UnitZ())), ry(Eigen::AngleAxisd(phi, Vec3::UnitY()));
  p.q = rz * ry * l.q0;
  p.w = dpsi * Vec3::UnitZ() + dphi * (rz * Vec3::UnitY());
  return p;
}

// A body on a wall going round a loop in t: tilted by tilt_y sin t about y
// and tilt_x cos t about x, sliding by ax sin t along x and bobbing by
// az sin 2t; its pose, velocity and angular velocity at t.
PathPoint wall_wobble(const Vec3& x0, double t, double tilt_y, double tilt_x, double ax, double az) {
  PathPoint p;
  const double phi = tilt_y * std::sin(t), chi = tilt_x * std::cos(t);
  const Eigen::Quaterniond ry(Eigen::AngleAxisd(phi, Vec3::UnitY())), rx(Eigen::AngleAxisd(chi, Vec3::UnitX()));
  p.q = ry * rx;
  p.w = tilt_y * std::cos(t) * Vec3::UnitY() - tilt_x * std::sin(t) * (ry * Vec3::UnitX());
  p.x = x0 + Vec3(ax * std::sin(t), 0, az * std::sin(2 * t));
  p.v = Vec3(ax * std::cos(t), 0, 2 * az * std::cos(2 * t));
  return p;
}

struct LoopResult {
  double loop_work = 0, energy_mean = 0, energy_min = 1e300, half_work = 0, half_drop = 0;
  bool points_fixed = true;
  std::size_t points = 0;
  std::uint64_t held = 0;  // evaluations from a held manifold
};

LoopResult run_loop(ContactLaw law, const Loop& l, int n, double persist = 0) {
  WorldSettings s = elastic_settings(law);
  s.manifold.hold_fraction = persist;
  World w(s);
  const double a = 0.005;
  const auto shp = w.add_shape(test::box_shape(a, a, a));
  const BodyMass m = w.polyhedron_mass(shp, 2650);
  w.add_polyhedron(shp, m, Vec3::Zero(), {1, 0, 0, 0}, BodyKind::fixed);
  const auto b = w.add_polyhedron(shp, m, l.x0, qa(l.q0));
  LoopResult r;
  std::vector<ContactRecord> rec;
  std::vector<double> g(n + 1), e(n + 1);
  if (persist > 0) {
    // the clip at the first pose, held from then on
    const PathPoint p = path(l, 0);
    w.set_position(b, p.x);
    w.set_orientation(b, qa(p.q));
    w.refresh_forces();
  }
  for (int k = 0; k <= n; ++k) {
    const double t = 2 * kPi * k / n;
    const PathPoint p = path(l, t);
    w.set_position(b, p.x);
    w.set_orientation(b, qa(p.q));
    w.refresh_forces();
    g[k] = w.force(b).dot(p.v) + w.torque(b).dot(p.w);
    e[k] = w.energy().elastic_normal;
    w.contacts(rec);
    if (k == 0) r.points = rec.size();
    r.points_fixed = r.points_fixed && rec.size() == r.points;
  }
  for (int k = 0; k < n; ++k) r.loop_work += g[k] * (2 * kPi / n), r.energy_mean += e[k] / n;
  for (int k = 0; k < n; ++k) r.energy_min = std::min(r.energy_min, e[k]);
  // Simpson over [0, pi / 2] (n / 4 intervals, n divisible by 8)
  const int h = n / 4;
  double sum = g[0] + g[h];
  for (int k = 1; k < h; ++k) sum += (k % 2 ? 4 : 2) * g[k];
  r.half_work = sum * (2 * kPi / n) / 3;
  r.half_drop = e[0] - e[h];
  r.held = w.profile().held;
  return r;
}

struct Case {
  const char* name;
  Loop loop;
  std::size_t manifold_points;  // expected manifold points (fixed along the loop)
};

std::vector<Case> cases() {
  const double a = 0.005, d0 = 1e-4;
  std::vector<Case> c;
  // Face-face, B offset by (2, 1.5) mm and twisted 0.2 rad: the clipped
  // polygon has incident vertices, incident edges crossing reference sides
  // and a reference corner inside the incident face.
  {
    Loop l{Vec3(0.002, 0.0015, 2 * a - d0), Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Vec3::UnitZ())), 2e-4, 2e-5,
           2e-3, 3e-3};
    c.push_back({"face-face", l, 4});
    // the same tilted 0.01 rad about x: one corner is the deepest all along
    // the loop (the point law's single point keeps its feature)
    l.q0 = Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Vec3::UnitX())) * l.q0;
    l.x0.z() -= 0.5e-4;
    c.push_back({"face-face tilted", l, 4});
  }
  // Edge-face: B on the edge along y (45 deg about y), tilted about x.
  {
    const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(0.005, Vec3::UnitX())) *
                                 Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 4, Vec3::UnitY()));
    double low = 0;
    for (int i = 0; i < 8; ++i) {
      const Vec3 v(i & 1 ? a : -a, i & 2 ? a : -a, i & 4 ? a : -a);
      low = std::min(low, (q * v).z());
    }
    Loop l{Vec3(0.001, 0.0005, a - low - d0), q, 2e-4, 2e-5, 1e-2, 2e-2};
    c.push_back({"edge-face", l, 2});
  }
  // Vertex-face: a corner of B down.
  {
    const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Vec3(1, 1, 1).normalized(), -Vec3::UnitZ()) *
                                 Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Vec3::UnitX()));
    double low = 0;
    for (int i = 0; i < 8; ++i) {
      const Vec3 v(i & 1 ? a : -a, i & 2 ? a : -a, i & 4 ? a : -a);
      low = std::min(low, (q * v).z());
    }
    Loop l{Vec3(0.0007, -0.001, a - low - d0), q, 2e-4, 2e-5, 5e-2, 5e-2};
    c.push_back({"vertex-face", l, 1});
  }
  return c;
}

class LoopWork : public ::testing::TestWithParam<ContactLaw> {};

TEST_P(LoopWork, NormalForceIsTheGradientOfTheLawsEnergy) {
  const ContactLaw law = GetParam();
  for (const Case& c : cases()) {
    // the point law's witness switches between tied corners on the level face
    if (law == ContactLaw::point && std::string(c.name) == "face-face") continue;
    const LoopResult r = run_loop(law, c.loop, 400);
    std::printf("%-9s %-16s points %zu: loop work %.3e J, mean energy %.3e J (ratio %.2e); quarter loop: work %.6e J, "
                "energy drop %.6e J\n",
                to_string(law).c_str(), c.name, r.points, r.loop_work, r.energy_mean,
                std::abs(r.loop_work) / r.energy_mean, r.half_work, r.half_drop);
    ASSERT_TRUE(r.points_fixed) << c.name << ": the point set changed along the loop";
    ASSERT_GT(r.energy_min, 0) << c.name << ": the contact opened along the loop";
    if (law == ContactLaw::manifold) EXPECT_EQ(r.points, c.manifold_points) << c.name;
    EXPECT_LT(std::abs(r.loop_work), 1e-9 * r.energy_mean) << c.name;
    // the work over a quarter loop is the energy's drop: the reported energy is the force's potential
    EXPECT_NEAR(r.half_work, r.half_drop, 1e-6 * r.energy_mean + 1e-6 * std::abs(r.half_drop)) << c.name;
    // the loop is not trivial: the energy changes along it by a fair part of itself
    EXPECT_GT(std::abs(r.half_drop), 1e-3 * r.energy_mean) << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Laws, LoopWork, ::testing::Values(ContactLaw::point, ContactLaw::manifold, ContactLaw::volume),
                         [](const auto& info) { return to_string(info.param); });

// A held manifold (ManifoldSettings::hold_fraction) is the exact gradient of
// its energy: the same loops with a tolerance the whole loop stays within,
// so the first pose's clip is held all the way round (face-face: until an
// overhanging corner of B comes deeper than the held points).
TEST(LoopWork, HeldManifoldIsTheGradientOfItsEnergy) {
  for (const Case& c : cases()) {
    if (c.manifold_points < 2) continue;  // a single point is never held
    const int n = 400;
    const LoopResult r = run_loop(ContactLaw::manifold, c.loop, n, 100);
    std::printf("held %-16s points %zu, %llu held evaluations: loop work %.3e J, mean energy %.3e J (ratio %.2e); "
                "quarter loop: work %.6e J, energy drop %.6e J\n",
                c.name, r.points, static_cast<unsigned long long>(r.held), r.loop_work, r.energy_mean,
                std::abs(r.loop_work) / r.energy_mean, r.half_work, r.half_drop);
    ASSERT_TRUE(r.points_fixed) << c.name;
    ASSERT_GT(r.energy_min, 0) << c.name;
    // held all the way round, but where a corner of B beyond A's face dips
    // below the face's plane (face-face: the overhanging corners as B
    // tilts), which ends the hold (persistent_manifold.hpp)
    if (std::string(c.name) != "face-face")
      EXPECT_EQ(r.held, static_cast<std::uint64_t>(n + 1)) << c.name << ": every pose is held";
    EXPECT_GT(r.held, 0u) << c.name;
    EXPECT_LT(std::abs(r.loop_work), 1e-9 * r.energy_mean) << c.name;
    EXPECT_NEAR(r.half_work, r.half_drop, 1e-6 * r.energy_mean + 1e-6 * std::abs(r.half_drop)) << c.name;
    EXPECT_GT(std::abs(r.half_drop), 1e-3 * r.energy_mean) << c.name;
  }
}

// A face of many corners on a wall: the manifold law's energy takes every
// corner below the wall's face, while the four points of the reduction (the
// springs' points) change as the deepest corner moves round the face. A
// 24-gon prism pressed 0.1 mm into a rectangle wall, its tilt turning once
// round (so the deepest corner goes round all 24) while it bobs and slides:
// no net work, and the four did change.
// The held manifold against a rectangle wall: a cube 0.1 mm into the wall's
// face, tilting, sliding and bobbing round a loop, with a tolerance the loop
// stays within: the clip of the first pose is held in the wall's frame all
// the way round, and its forces do no net work.
TEST(LoopWork, HeldManifoldOnAWallIsTheGradientOfItsEnergy) {
  WorldSettings s = elastic_settings(ContactLaw::manifold);
  s.manifold.hold_fraction = 100;  // of the 0.1 mm depth: the loop's motion
  World w(s);
  const double a = 0.005, d0 = 1e-4;
  const auto shp = w.add_shape(test::box_shape(a, a, a));
  // 16 mm wide: the cube's face stays over the rectangle all round the loop,
  // its bounding sphere (8.7 mm) reaches within R of the edges, so the box
  // solid is clipped (over the face alone the wall meets it as a plane)
  w.add_wall(Wall::rectangle(Vec3::Zero(), Vec3::UnitZ(), Vec3::UnitX(), 0.008, 0.008));
  const Vec3 x0(0.001, -0.002, a - d0);
  const auto b = w.add_polyhedron(shp, w.polyhedron_mass(shp, 2650), x0, {1, 0, 0, 0});
  const double tilt = 4e-3, ax = 2e-4, az = 1e-5;
  auto at = [&](double t) { return wall_wobble(x0, t, tilt, 0.5 * tilt, ax, az); };
  const int n = 400;
  std::vector<double> g(n + 1);
  double energy = 0;
  std::vector<ContactRecord> rec;
  for (int k = -1; k <= n; ++k) {  // k = -1: the clip that is held
    const PathPoint p = at(2 * kPi * std::max(k, 0) / n);
    w.set_position(b, p.x);
    w.set_orientation(b, qa(p.q));
    w.refresh_forces();
    if (k < 0) continue;
    g[k] = w.force(b).dot(p.v) + w.torque(b).dot(p.w);
    energy += w.energy().elastic_normal / n;
    w.contacts(rec);
    ASSERT_EQ(rec.size(), 4u) << "sample " << k;
  }
  double loop = 0;
  for (int k = 0; k < n; ++k) loop += g[k] * (2 * kPi / n);
  std::printf("held cube on a wall, %llu held evaluations: loop work %.3e J, mean energy %.3e J (ratio %.2e)\n",
              static_cast<unsigned long long>(w.profile().held), loop, energy, std::abs(loop) / energy);
  EXPECT_EQ(w.profile().held, static_cast<std::uint64_t>(n + 1));
  EXPECT_LT(std::abs(loop), 1e-9 * energy);
}

TEST(LoopWork, ManyCornerFaceOnAWallKeepsItsEnergyWhereTheFourChange) {
  const WorldSettings s = elastic_settings(ContactLaw::manifold);
  World w(s);
  const double r = 0.005, hz = 0.003, d0 = 1e-4;
  std::vector<Vec3> corners;
  for (int k = 0; k < 24; ++k)
    for (double z : {-hz, hz}) corners.emplace_back(r * std::cos(2 * kPi * k / 24), r * std::sin(2 * kPi * k / 24), z);
  const auto shp = w.add_shape(ConvexShape::from_points(corners));
  const BodyMass m = w.polyhedron_mass(shp, 2650);
  w.add_wall(Wall::rectangle(Vec3::Zero(), Vec3::UnitZ(), Vec3::UnitX(), 0.05, 0.05));
  const Vec3 x0(0, 0, hz - d0);
  const auto b = w.add_polyhedron(shp, m, x0, {1, 0, 0, 0});
  // tilt 4e-3 rad moves the corners' depths by 2e-5 m: all 24 stay below the face
  const double tilt = 4e-3, ax = 2e-4, az = 1e-5;
  auto at = [&](double t) { return wall_wobble(x0, t, tilt, tilt, ax, az); };
  const int n = 400;
  std::vector<double> g(n + 1);
  double energy = 0;
  int changes = 0;
  std::vector<ContactRecord> rec, last;
  for (int k = 0; k <= n; ++k) {
    const PathPoint p = at(2 * kPi * k / n);
    w.set_position(b, p.x);
    w.set_orientation(b, qa(p.q));
    w.refresh_forces();
    g[k] = w.force(b).dot(p.v) + w.torque(b).dot(p.w);
    energy += w.energy().elastic_normal / n;
    w.contacts(rec);
    ASSERT_EQ(rec.size(), 4u) << "sample " << k;
    // a point farther than 1 mm from every point of the last sample: another corner
    if (k > 0)
      for (const ContactRecord& c : rec) {
        double near = 1e300;
        for (const ContactRecord& o : last) near = std::min(near, (c.point - o.point).norm());
        changes += near > 1e-3;
      }
    last = rec;
  }
  double loop = 0;
  for (int k = 0; k < n; ++k) loop += g[k] * (2 * kPi / n);
  std::printf("24-gon on a wall: loop work %.3e J, mean energy %.3e J (ratio %.2e), %d changes of the four\n", loop,
              energy, std::abs(loop) / energy, changes);
  EXPECT_GT(changes, 0) << "the loop never changed the reduction's four: not a test of the rule";
  EXPECT_LT(std::abs(loop), 1e-9 * energy);
}

// ---------------------------------------------------------------------------
// Walls are solids.

// A cube pressed 0.1 mm into an upper wall (normal +x, above z = 0) is driven
// down across the shear plane, where the lower wall's face stands 2 mm further
// out (x = 2 mm, below z = 0): the cube's lowest corner meets the lower
// wall's top edge. With rectangles seen as planes the corner switched on 2 mm
// deep in one step; as solids the depth grows from zero, so the lower wall's
// force changes per step by at most the law's largest stiffness times the
// depth change (|v| dt per point; the manifold law's depth Hessian is at
// most 2^(2/q - 1) (q - 1) kn = 4.16 kn, q = 8, times sqrt(4 points)).
TEST(WallSolids, CubeDrivenAcrossTheGapEdgeMeetsItContinuously) {
  for (ContactLaw law : {ContactLaw::point, ContactLaw::manifold, ContactLaw::volume}) {
    WorldSettings s;
    s.laws.law = law;
    s.laws.material.kn = 1e5;
    s.laws.material.friction = 0.5;
    s.dt = 1e-6;
    World w(s);
    const double a = 0.005, gap = 0.002, d0 = 1e-4, v = 0.2;
    const auto upper = w.add_wall(Wall::rectangle({0, 0, 0.05}, Vec3::UnitX(), Vec3::UnitY(), 0.05, 0.05));
    const auto lower = w.add_wall(Wall::rectangle({gap, 0, -0.05}, Vec3::UnitX(), Vec3::UnitY(), 0.05, 0.05));
    const auto shp = w.add_shape(test::box_shape(a, a, a));
    // tilted so that its lowest corner is 1.1 mm from the face on the upper wall
    const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(-0.1, Vec3::UnitZ())) *
                                 Eigen::Quaterniond(Eigen::AngleAxisd(-0.1, Vec3::UnitY())) *
                                 Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Vec3::UnitX()));
    double xmin = 1, zmin = 1, x_low = 0;
    for (int i = 0; i < 8; ++i) {
      const Vec3 p = q * Vec3(i & 1 ? a : -a, i & 2 ? a : -a, i & 4 ? a : -a);
      xmin = std::min(xmin, p.x());
      if (p.z() < zmin) zmin = p.z(), x_low = p.x();
    }
    ASSERT_LT(x_low - xmin - d0, gap) << "the lowest corner must be in front of the lower wall's face";
    // driven by its own inertia: a density of 1e12 kg/m^3 keeps its velocity
    // to 1e-7 over the run (walls meet free and force-driven bodies only)
    const auto b = w.add_polyhedron(shp, w.polyhedron_mass(shp, 1e12), Vec3(-d0 - xmin, 0, 0.002 - zmin), qa(q));
    w.set_velocity(b, Vec3(0, 0, -v));
    w.refresh_forces();
    const double kmax = (law == ContactLaw::manifold ? 4.17 * 2 : 1.0) * s.laws.material.kn;
    Vec3 prev = w.wall(lower).force;
    double worst = 0, peak = 0;
    // the corner from 2 mm above the shear plane to 0.6 mm below: deeper, the
    // way out through the lower wall's face (1 mm) becomes the shorter one
    // and the normal of any penetration-depth law turns from +z to +x
    const int steps = static_cast<int>(0.0026 / (v * s.dt));
    for (int k = 0; k < steps; ++k) {
      w.step();
      const Vec3 f = w.wall(lower).force;
      worst = std::max(worst, (f - prev).norm());
      peak = std::max(peak, f.norm());
      prev = f;
      ASSERT_GT(w.wall(upper).force.norm(), 0) << "the cube left the upper wall";
    }
    const double bound = kmax * v * s.dt;
    std::printf("%-9s lower wall force: peak %.3f N, largest change per step %.3e N (bound k v dt = %.3e N)\n",
                to_string(law).c_str(), peak, worst, bound);
    EXPECT_GT(peak, law == ContactLaw::volume ? 0.0 : 50 * bound) << to_string(law) << ": the corner did not reach the lower wall";
    if (law != ContactLaw::volume) {
      EXPECT_LE(worst, bound * (1 + 1e-9)) << to_string(law);
    } else {
      // volume law: force ~ V S; its stiffness is the calibrated one, checked
      // against the depth change only for continuity (no step larger than a
      // small fraction of the peak)
      EXPECT_LT(worst, 1e-2 * peak) << to_string(law);
    }
  }
}

// Over its face, away from its edges, a rectangle wall is its plane: a cut
// sphere bouncing and rocking on a rectangle 20 cm wide follows, bit for bit,
// the trajectory it has on the plane of that rectangle (every law; the
// rectangle's box solid is clipped only where the body's part below the face
// comes within reach of an edge). The volume law's undamped bounce also keeps
// its energy to 1e-3 of the initial kinetic energy (measured 1.7e-4); the
// linear laws' balance is printed (their force has a kink where each corner
// touches down, and the point law's jumps between corners).
TEST(WallSolids, OverItsFaceARectangleIsItsPlane) {
  for (ContactLaw law : {ContactLaw::point, ContactLaw::manifold, ContactLaw::volume}) {
    Vec3 end[2];
    double ke0 = 0, worst = 0, touched = 0;
    for (int rect = 0; rect < 2; ++rect) {
      WorldSettings s;
      s.laws.law = law;
      s.laws.volume_calibration = VolumeCalibration::sphere_pair;
      s.laws.material.kn = 1e6;
      s.gravity = Vec3(0, 0, -981);
      World w(s);
      const double r = 0.01;
      const auto sh = w.add_shape(test::cut_sphere_shape(r, 120, 0.4));
      if (rect) w.add_wall(Wall::rectangle(Vec3::Zero(), Vec3::UnitZ(), Vec3::UnitX(), 0.1, 0.1));
      else w.add_wall(Wall::plane(Vec3::Zero(), Vec3::UnitZ()));
      const auto b = w.add_polyhedron(sh, w.polyhedron_mass(sh, 2650), Vec3(0, 0, 1.3 * r), {0.8, 0.4, 0.3, 0.2});
      w.set_velocity(b, Vec3(0.05, -0.02, -0.5));
      w.set_angular_velocity(b, Vec3(3, -5, 2));
      w.reset_energy();
      ke0 = w.energy().kinetic();
      for (int k = 0; k < 200; ++k) {
        w.step(100);
        const EnergyTerms e = w.energy();
        if (rect) worst = std::max(worst, std::abs(e.balance)), touched = std::max(touched, e.elastic_normal);
      }
      end[rect] = w.position(b);
      ASSERT_LT(std::abs(end[rect].x()) + r, 0.1) << "the body left the rectangle's face";
    }
    std::printf("%-9s rectangle against plane: end positions differ by %.3e m; undamped bounce: |balance| <= %.3e of "
                "the kinetic energy\n", to_string(law).c_str(), (end[1] - end[0]).norm(), worst / ke0);
    EXPECT_GT(touched, 0) << to_string(law);
    EXPECT_EQ(end[0], end[1]) << to_string(law);
    if (law == ContactLaw::volume) EXPECT_LT(worst, 1e-3 * ke0) << to_string(law);
  }
}

// A closed box of six rectangle walls, 4 cm wide, and pebbles (cut spheres,
// spheres) thrown at every face, edge and corner at 3 m/s: none passes
// through or lodges behind a wall (every centre stays inside the box).
TEST(WallSolids, PebblesThrownAtEveryWallEdgeAndCornerStayInTheBox) {
  for (ContactLaw law : {ContactLaw::point, ContactLaw::manifold, ContactLaw::volume}) {
    WorldSettings s;
    s.laws.law = law;
    s.laws.material.kn = 2e5;
    s.laws.restitution = 0.5;
    s.laws.material.friction = 0.3;
    World w(s);
    const double hw = 0.02, r = 0.004;
    w.add_wall(Wall::rectangle({0, 0, 0}, Vec3::UnitZ(), Vec3::UnitX(), hw, hw));
    w.add_wall(Wall::rectangle({-hw, 0, hw}, Vec3::UnitX(), Vec3::UnitY(), hw, hw));
    w.add_wall(Wall::rectangle({hw, 0, hw}, -Vec3::UnitX(), Vec3::UnitY(), hw, hw));
    w.add_wall(Wall::rectangle({0, -hw, hw}, Vec3::UnitY(), Vec3::UnitX(), hw, hw));
    w.add_wall(Wall::rectangle({0, hw, hw}, -Vec3::UnitY(), Vec3::UnitX(), hw, hw));
    w.add_wall(Wall::rectangle({0, 0, 2 * hw}, -Vec3::UnitZ(), Vec3::UnitX(), hw, hw));  // the lid
    const auto shp = w.add_shape(test::cut_sphere_shape(r, 60));
    const BodyMass m = w.polyhedron_mass(shp, 2650);
    std::vector<std::uint32_t> bodies;
    int k = 0;
    // aim at the floor's centre, its 4 edges and 4 corners, and the side walls' centres and top corners
    for (int ix = -1; ix <= 1; ++ix)
      for (int iy = -1; iy <= 1; ++iy) {
        const Vec3 target(0.95 * hw * ix, 0.95 * hw * iy, 0.0);
        const Vec3 start(0.5 * hw * ix, 0.5 * hw * iy, hw);
        const Vec3 dir = (target - start).normalized();
        const Quat4 q = axis_angle(Vec3(1, 0.3 * k, 0.1), 0.7 * k);
        const auto b = (k % 2) ? w.add_sphere(r, World::sphere_mass(r, 2650), start) : w.add_polyhedron(shp, m, start, q);
        w.set_velocity(b, 3.0 * dir);
        w.set_angular_velocity(b, Vec3(50.0 * k, -30, 20));
        bodies.push_back(b);
        ++k;
      }
    const int steps = kSanitized ? 4000 : 20000;
    double worst = 1;
    for (int i = 0; i < steps; i += 100) {
      w.step(100);
      for (auto b : bodies) {
        const Vec3 x = w.position(b);
        worst = std::min({worst, hw - std::abs(x.x()), hw - std::abs(x.y()), x.z(), 2 * hw - x.z()});
      }
    }
    std::printf("%-9s %d steps: the centre nearest a wall is %.4f m inside (radius %.4f m)\n", to_string(law).c_str(),
                steps, worst, r);
    EXPECT_GT(worst, 0.5 * r) << to_string(law) << ": a pebble went into or through a wall";
  }
}

}  // namespace
}  // namespace polydem

namespace polydem {
namespace {

// The manifold law's normal energy is never below the single point's,
// 1/2 kn d^2 with d the contact's penetration depth from the narrowphase
// (computed here on its own, cold): a clip that misses the deepest feature
// (the normal within a face's alignment but the other body's deepest vertex
// beyond that face's sides) gives way to the single point, so its energy
// does not drop to its shallow points'. Two cut spheres, B pressed on a
// random face of A near or past that face's edge, normal tilted up to a
// degree, random orientation of B.
TEST(ManifoldEnergy, NeverBelowTheSinglePointOfTheContactDepth) {
  const WorldSettings s = elastic_settings(ContactLaw::manifold);
  World w(s);
  const double r = 0.005;
  const ConvexShape sa = test::cut_sphere_shape(r, 80, 0.5), sb = test::cut_sphere_shape(r, 60, 0.3);
  const auto ia = w.add_shape(sa), ib = w.add_shape(sb);
  w.add_polyhedron(ia, w.polyhedron_mass(ia, 2650), Vec3::Zero(), {1, 0, 0, 0}, BodyKind::fixed);
  const auto b = w.add_polyhedron(ib, w.polyhedron_mass(ib, 2650), Vec3(0, 0, 3 * r));
  Random rng(7);
  ContactWorkspace ws;
  int measured = 0, clipped = 0, worst_at = -1;
  double worst = INFINITY;
  std::vector<ContactRecord> rec;
  const int poses = kSanitized ? 400 : 4000;
  for (int k = 0; k < poses; ++k) {
    const std::uint32_t f = static_cast<std::uint32_t>(rng.below(sa.face_count()));
    const auto fv = sa.face(f);
    Vec3 centre = Vec3::Zero();
    double reach = 0;
    for (std::uint32_t v : fv) centre += sa.vertices[v];
    centre /= static_cast<double>(fv.size());
    for (std::uint32_t v : fv) reach = std::max(reach, (sa.vertices[v] - centre).norm());
    const Vec3 nf = sa.face_planes[f].normal;
    const Vec3 t1 = nf.unitOrthogonal(), t2 = nf.cross(t1);
    const double rho = 1.4 * reach * std::sqrt(rng.uniform()), az = rng.uniform(0, 2 * std::numbers::pi);
    const Vec3 p = centre + rho * (std::cos(az) * t1 + std::sin(az) * t2);
    const Vec3 u = Eigen::AngleAxisd(rng.uniform(0, 1) * std::numbers::pi / 180, t1) * nf;
    Eigen::Quaterniond q(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    if (q.norm() < 1e-3) continue;
    q.normalize();
    const Mat3 rb = q.toRotationMatrix();
    // B's lowest vertex along -u at p, pressed in by up to 1 % of r
    std::uint32_t lo = 0;
    for (std::uint32_t i = 1; i < sb.vertex_count(); ++i)
      if ((rb * sb.vertices[i]).dot(u) < (rb * sb.vertices[lo]).dot(u)) lo = i;
    const Vec3 xb = p - rng.uniform(0, 0.01) * r * u - rb * sb.vertices[lo];
    const ConvexContact cc = collide(sa, Pose{Mat3::Identity(), Vec3::Zero()}, sb, Pose{rb, xb}, ws);
    if (cc.status != ContactStatus::penetrating || !(cc.distance < 0)) continue;
    w.set_position(b, xb);
    w.set_orientation(b, {q.w(), q.x(), q.y(), q.z()});
    w.refresh_forces();
    w.contacts(rec);
    if (rec.empty()) continue;
    ++measured;
    clipped += rec.size() > 1;
    const double single = 0.5 * s.laws.material.kn * cc.distance * cc.distance;
    const double ratio = w.energy().elastic_normal / single;
    if (ratio < worst) worst = ratio, worst_at = k;
  }
  EXPECT_GT(measured, poses / 4);
  EXPECT_GT(clipped, measured / 20);  // the case is exercised
  // the law's depth and the cold narrowphase's agree to their tolerances
  EXPECT_GT(worst, 1 - 1e-5) << "pose " << worst_at << " of " << measured << " (" << clipped << " clipped)";
}

}  // namespace
}  // namespace polydem
