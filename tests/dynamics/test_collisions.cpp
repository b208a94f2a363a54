// Binary collisions against closed forms: contact duration pi sqrt(m_eff / kn)
// and the restitution coefficient of the linear spring-dashpot.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dyn_fixtures.hpp"

using namespace polydem;

namespace {

struct Outcome {
  double duration = 0;
  double restitution = 0;
};

// Runs until the pair separates; the contact lasts while any contact exists.
template <class Touching, class Speed>
Outcome run_collision(World& w, double v0, Touching touching, Speed speed, int max_steps = 200000) {
  bool started = false;
  std::int64_t first = 0, last = 0;
  for (int i = 0; i < max_steps; ++i) {
    w.step();
    const bool t = touching();
    if (t && !started) started = true, first = w.step_count();
    if (started && !t) {
      last = w.step_count();
      break;
    }
  }
  Outcome o;
  const double dt = w.time_step().used;
  o.duration = (last - first) * dt;
  o.restitution = speed() / v0;
  return o;
}

}  // namespace

class SphereHeadOn : public ::testing::TestWithParam<double> {};

TEST_P(SphereHeadOn, DurationAndRestitution) {
  const double e = GetParam();
  WorldSettings s;
  s.laws.material.kn = 1e5;
  s.laws.restitution = e;
  s.laws.material.friction = 0.4;
  s.dt = 2e-6;
  World w(s);
  const double r = 0.01, rho = 2650;
  const BodyMass m = World::sphere_mass(r, rho);
  const auto a = w.add_sphere(r, m, Vec3(-r - 1e-4, 0, 0));
  const auto b = w.add_sphere(r, m, Vec3(r + 1e-4, 0, 0));
  const double v0 = 0.5;
  w.set_velocity(a, Vec3(v0 / 2, 0, 0));
  w.set_velocity(b, Vec3(-v0 / 2, 0, 0));
  const Outcome o = run_collision(
      w, v0, [&] { return w.contact_count() > 0; }, [&] { return (w.velocity(b) - w.velocity(a)).x(); });
  const double meff = m.mass / 2;
  const double zeta = damping_ratio_from_restitution(e);
  const double wn = std::sqrt(s.laws.material.kn / meff);
  const double t_expected = std::numbers::pi / (wn * std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(o.duration, t_expected, 3 * s.dt + 1e-3 * t_expected);
  EXPECT_NEAR(o.restitution, e, 1e-2 * e);  // O(omega dt) from the half-step velocity in the dashpot
  // momentum conserved exactly (equal and opposite forces)
  EXPECT_NEAR((w.velocity(a) + w.velocity(b)).norm(), 0, 1e-12);
}
INSTANTIATE_TEST_SUITE_P(Restitution, SphereHeadOn, ::testing::Values(1.0, 0.7, 0.3));

class CubeOnWall : public ::testing::TestWithParam<ContactLaw> {};

// A cube falls face-on (no gravity, given speed) onto a plane wall: all four
// corners touch at once, at equal depths. The point law's single point and
// the volume law (the face is the reference area) have stiffness kn; the
// manifold's four points share E = 1/2 kn (sum d_i^8)^(1/4) = 1/2 4^(1/4) kn d^2,
// stiffness 4^(1/4) kn. Duration pi / (omega sqrt(1 - zeta^2)) with
// omega = sqrt(k / m), and the dashpot follows the contact's stiffness, so
// the restitution is e for every law.
double face_stiffness(ContactLaw law, double kn) { return law == ContactLaw::manifold ? std::pow(4.0, 0.25) * kn : kn; }

TEST_P(CubeOnWall, FaceOnDurationAndRestitution) {
  for (double e : {1.0, 0.5}) {
    WorldSettings s;
    s.laws.law = GetParam();
    s.laws.material.kn = 1e5;
    s.laws.restitution = e;
    s.dt = 2e-6;
    const double h = 0.01;
    s.laws.volume_reference_area = 4 * h * h;  // volume: the user's flat reference face
    World w(s);
    const auto shp = w.add_shape(test::box_shape(h, h, h));
    const BodyMass m = w.polyhedron_mass(shp, 2650);
    const auto b = w.add_polyhedron(shp, m, Vec3(0, 0, h + 1e-5));
    w.add_wall(Wall::plane(Vec3::Zero(), Vec3::UnitZ()));
    const double v0 = 0.3;
    w.set_velocity(b, Vec3(0, 0, -v0));
    std::vector<ContactRecord> rec;
    const Outcome o = run_collision(
        w, v0,
        [&] {
          w.contacts(rec);
          return !rec.empty();
        },
        [&] { return w.velocity(b).z(); });
    const double zeta = damping_ratio_from_restitution(e);
    const double k = face_stiffness(GetParam(), s.laws.material.kn);
    const double t_expected = std::numbers::pi / (std::sqrt(k / m.mass) * std::sqrt(1 - zeta * zeta));
    EXPECT_NEAR(o.duration, t_expected, 3 * s.dt + 1e-3 * t_expected) << "e = " << e;
    EXPECT_NEAR(o.restitution, e, 1e-2 * e);  // O(omega dt) from the half-step velocity in the dashpot
    // face-on: no rotation picked up
    EXPECT_LT(w.angular_velocity(b).norm(), 1e-9);
  }
}
// volume: the cube face is set as the reference area (the user's override of
// the sphere-pair calibration), so the flat contact's stiffness is exactly kn
// (F = c V |S| = kn d for V = A d, |S| = A = A_ref).
INSTANTIATE_TEST_SUITE_P(Laws, CubeOnWall, ::testing::Values(ContactLaw::point, ContactLaw::manifold, ContactLaw::volume));

// Two cubes face-on (polyhedron-polyhedron): same closed form with m_eff = m / 2.
TEST_P(CubeOnWall, CubeCubeFaceOnDuration) {
  WorldSettings s;
  s.laws.law = GetParam();
  s.laws.material.kn = 1e5;
  s.dt = 2e-6;
  const double h = 0.01;
  s.laws.volume_reference_area = 4 * h * h;  // volume: the face is the reference, stiffness kn
  World w(s);
  const auto shp = w.add_shape(test::box_shape(h, h, h));
  const BodyMass m = w.polyhedron_mass(shp, 2650);
  const auto a = w.add_polyhedron(shp, m, Vec3(0, 0, -h - 1e-5));
  const auto b = w.add_polyhedron(shp, m, Vec3(0, 0, h + 1e-5));
  const double v0 = 0.3;
  w.set_velocity(a, Vec3(0, 0, v0 / 2));
  w.set_velocity(b, Vec3(0, 0, -v0 / 2));
  const Outcome o = run_collision(
      w, v0, [&] { return w.contact_count() > 0; }, [&] { return (w.velocity(b) - w.velocity(a)).z(); });
  const double t_expected = std::numbers::pi * std::sqrt(m.mass / 2 / face_stiffness(GetParam(), s.laws.material.kn));
  EXPECT_NEAR(o.duration, t_expected, 3 * s.dt + 1e-3 * t_expected);
  EXPECT_NEAR(o.restitution, 1.0, 1e-3);
}

TEST(RollingResistance, SpinOnAPressedSphereDecaysAtMuRReffFnAndIsBookedAsFriction) {
  // A sphere spinning about an axis in the contact plane, pressed by d0 into a
  // fixed one, frictionless, without gravity or dashpot: the rolling torque
  // is mu_r R_eff kn d (R_eff = r_a r_b / (r_a + r_b)) against the spin, so
  // omega falls linearly at mu_r R_eff kn d / I, and the rotational energy it
  // loses is booked as friction dissipation.
  WorldSettings s;
  s.laws.material.kn = 1e5;
  s.laws.material.friction = 0;
  s.laws.restitution = 1;
  s.laws.rolling_friction = 0.05;
  s.gravity = Vec3::Zero();
  s.dt = 1e-6;
  World w(s);
  const double ra = 0.02, rb = 0.01, rho = 2650, d0 = 1e-4;
  w.add_sphere(ra, World::sphere_mass(ra, rho), Vec3(0, 0, 0), BodyKind::fixed);
  // Its mass 1e4 x the solid's (inertia kept), so that the normal force
  // hardly moves it: over the run it separates by kn d0 / m (n dt)^2 / 2,
  // 4.5e-6 of d0.
  BodyMass mb = World::sphere_mass(rb, rho);
  mb.mass *= 1e4;
  const auto b = w.add_sphere(rb, mb, Vec3(ra + rb - d0, 0, 0));
  const double w0 = 50;
  w.set_angular_velocity(b, Vec3(0, 0, w0));
  const double ib = w.inertia(b).x();
  const int n = 100;
  w.step(n);
  const double reff = ra * rb / (ra + rb);
  const double expected = w0 - n * s.dt * s.laws.rolling_friction * reff * s.laws.material.kn * d0 / ib;
  EXPECT_NEAR(w.angular_velocity(b).z(), expected, 1e-4 * (w0 - expected));
  EXPECT_NEAR(w.angular_velocity(b).x(), 0, 1e-12);
  const EnergyTerms e = w.energy();
  const double lost = 0.5 * ib * (w0 * w0 - w.angular_velocity(b).squaredNorm());
  EXPECT_NEAR(e.friction_dissipated, lost, 1e-3 * lost);
}
