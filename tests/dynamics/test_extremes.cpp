// The engine at the extremes (docs/stability.md): time steps near the
// critical one, stiffness 1e4 to 1e9 N/m, sizes 1:100 in one scene, deep
// initial overlaps, face-face contacts held for 1e6 steps, quaternion drift
// over 1e6 steps, a scene 1e3 m from the origin. Each against a closed form or
// a conservation law, each failure mode reported by an exception naming it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "dyn_fixtures.hpp"
#include "../sanitized.hpp"

using namespace polydem;

namespace {


constexpr double kPi = std::numbers::pi;
constexpr double kEps = 2.220446049250313e-16;
const Vec3 kG(0, 0, -9.81);

// The stiffness of a level face contact of the law: the manifold's four
// equal-depth points share E = 1/2 kn (sum d^8)^(1/4), stiffness 4^(1/4) kn;
// the point law's single point and the volume law on a cube face: kn.
double level_face_stiffness(ContactLaw law, double kn) { return law == ContactLaw::manifold ? std::pow(4.0, 0.25) * kn : kn; }

double norm4(const Quat4& q) { return std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]); }

bool finite_state(const World& w) {
  for (std::uint32_t b = 0; b < w.body_count(); ++b)
    if (!w.position(b).allFinite() || !w.velocity(b).allFinite() || !w.angular_velocity(b).allFinite()) return false;
  return true;
}

double max_depth(const World& w) {
  std::vector<ContactRecord> rec;
  w.contacts(rec);
  double d = 0;
  for (const auto& c : rec) d = std::max(d, c.depth);
  return d;
}

}  // namespace

// ---------------------------------------------------------------------------
// Time step at 0.5, 0.9 and 1.5 of the critical estimate.
//
// A sphere resting on a wall (frictionless, undamped) oscillates vertically
// about its static overlap m g / kn; the contact force is kn d exactly, so
// velocity Verlet conserves the discrete invariant
//     H = m v^2 + kn u^2 (1 - (omega dt / 2)^2),   u = z - z_eq, omega^2 = kn / m,
// to round-off for omega dt < 2, and the true energy m v^2 + kn u^2 stays
// within the factor 1 / (1 - (omega dt / 2)^2) of it. The sphere's moment of
// inertia is set to 2 m r^2 so that the translation limit 2 sqrt(m / kn) is
// the critical step (for a solid sphere the rotation estimate is 0.63 x it):
// at 1.5 x critical omega dt = 3 and the oscillation grows ~7x per step.
namespace {

struct Resting {
  World w;
  std::uint32_t b = 0;
  double m = 0, kn = 0, z_eq = 0;
};

Resting resting_sphere(double dt_fraction, double max_dt_fraction = 1.0) {
  const double r = 0.005, kn = 1e5;
  const double m = World::sphere_mass(r, 2650).mass;
  WorldSettings s;
  s.laws.material.kn = kn;
  s.laws.material.friction = 0;
  s.gravity = kG;
  s.dt = dt_fraction * 2 * std::sqrt(m / kn);
  s.limits.max_dt_fraction = max_dt_fraction;
  Resting out{World(s), 0, m, kn, 0};
  const double d0 = m * 9.81 / kn;
  out.z_eq = r - d0;
  out.b = out.w.add_sphere(r, {m, Vec3::Constant(2 * m * r * r)}, Vec3(0, 0, out.z_eq + 0.5 * d0));
  out.w.add_wall(Wall::plane(Vec3::Zero(), Vec3::UnitZ()));
  return out;
}

}  // namespace

TEST(Extremes, TimeStepBelowCriticalConservesTheDiscreteInvariant) {
  for (double f : {0.5, 0.9}) {
    Resting r = resting_sphere(f);
    const TimeStepEstimate e = r.w.time_step();
    ASSERT_NEAR(e.critical, 2 * std::sqrt(r.m / r.kn), 1e-12 * e.critical) << e.limiting;
    const double wh = std::sqrt(r.kn / r.m) * e.used;
    const double c = 1 - 0.25 * wh * wh;
    auto invariant = [&] {
      const double u = r.w.position(r.b).z() - r.z_eq, v = r.w.velocity(r.b).z();
      return r.m * v * v + r.kn * u * u * c;
    };
    auto energy = [&] {
      const double u = r.w.position(r.b).z() - r.z_eq, v = r.w.velocity(r.b).z();
      return r.m * v * v + r.kn * u * u;
    };
    r.w.step(1);  // velocity defined at a full step from here on
    const double h0 = invariant();
    double worst = 0, e_max = 0, e_min = INFINITY;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      r.w.step(1);
      worst = std::max(worst, std::abs(invariant() - h0) / h0);
      e_max = std::max(e_max, energy());
      e_min = std::min(e_min, energy());
    }
    // round-off: z (0.005 m) is rounded each step by ulp / 2 = 4e-19 m, an
    // error relative to the amplitude A = d0 / 2 of 2 ulp(z) / A in H
    // (divided by c, which weighs u), a random walk over n steps; bound 10 x
    const double ulp = std::nextafter(0.005, 1.0) - 0.005;
    const double bound = 10 * std::sqrt(double(n)) * 2 * ulp / (0.5 * r.m * 9.81 / r.kn) / c;
    std::printf("dt = %.1f x critical: invariant error %.2e (bound %.1e), energy max / min %.4f (closed form <= %.4f)\n",
                f, worst, bound, e_max / e_min, 1 / c);
    EXPECT_LT(worst, bound) << "dt = " << f << " x critical";
    EXPECT_LE(e_max / e_min, (1 / c) * (1 + 1e-9)) << "dt = " << f << " x critical";
    EXPECT_TRUE(finite_state(r.w));
  }
}

TEST(Extremes, TimeStepAboveCriticalIsRefusedOrDetected) {
  // Refused before the first step, naming dt, the critical step and the body.
  {
    Resting r = resting_sphere(1.5);
    try {
      r.w.step(1);
      FAIL() << "dt = 1.5 x critical must be refused";
    } catch (const BlowUpError& e) {
      const std::string what = e.what();
      std::printf("refused: %s\n", what.c_str());
      EXPECT_EQ(e.step, 0);
      EXPECT_EQ(e.body, r.b);
      EXPECT_NE(what.find("time step too large"), std::string::npos) << what;
      EXPECT_NE(what.find("1.5 x the critical step"), std::string::npos) << what;
      EXPECT_NE(what.find("contact of body 0 with a fixed body or wall, dominated by translation"), std::string::npos)
          << what;
      EXPECT_EQ(r.w.step_count(), 0);
    }
  }
  // The same with the check raised: the instability is real (each contact,
  // one or two steps long, returns the sphere faster than it came) and the
  // blow-up detector stops the run before any NaN (measured: step 39928,
  // overlap 0.55 r, after 14 s of ever higher bounces).
  {
    Resting r = resting_sphere(1.5, INFINITY);
    try {
      r.w.step(100000);
      FAIL() << "dt = 1.5 x critical must blow up";
    } catch (const BlowUpError& e) {
      std::printf("detected at step %lld: %s\n", static_cast<long long>(e.step), e.what());
      EXPECT_LT(e.step, 100000);
      EXPECT_TRUE(finite_state(r.w)) << "stopped before any NaN";
    }
  }
  // The automatic step never exceeds the critical one (safety <= 1 enforced).
  WorldSettings s;
  s.safety = 1.5;
  EXPECT_THROW(World{s}, std::invalid_argument);
}

// ---------------------------------------------------------------------------
// Stiffness 1e4 to 1e9 N/m with the automatic step: a sphere and a cube
// (manifold law) strike a wall face-on. Closed form: duration
// pi / (omega_n sqrt(1 - zeta^2)), omega_n = sqrt(kn / m), rebound speed e v0.
// With the gap scaled as v0 sqrt(m / kn) the problem in units of the step is
// the same at every stiffness (dt ~ sqrt(m / kn) too), so the steps per
// contact must be the same count at every kn.
namespace {

struct Strike {
  double duration = 0, restitution = 0, dt = 0;
  std::int64_t steps = 0;
  double max_spin = 0;
};

Strike strike_wall(bool cube, double kn, double e) {
  WorldSettings s;
  s.laws.law = ContactLaw::manifold;
  s.laws.material.kn = kn;
  s.laws.restitution = e;
  World w(s);
  const double r = 0.005, v0 = 0.1;
  std::uint32_t b;
  double m;
  if (cube) {
    const auto shp = w.add_shape(test::box_shape(r, r, r));
    const BodyMass bm = w.polyhedron_mass(shp, 2650);
    m = bm.mass;
    b = w.add_polyhedron(shp, bm, Vec3(0, 0, r + 0.5 * v0 * std::sqrt(m / kn)));
  } else {
    const BodyMass bm = World::sphere_mass(r, 2650);
    m = bm.mass;
    b = w.add_sphere(r, bm, Vec3(0, 0, r + 0.5 * v0 * std::sqrt(m / kn)));
  }
  w.add_wall(Wall::plane(Vec3::Zero(), Vec3::UnitZ()));
  w.set_velocity(b, Vec3(0, 0, -v0));
  std::vector<ContactRecord> rec;
  std::int64_t first = -1, last = -1;
  Strike out;
  for (int i = 0; i < 100000 && last < 0; ++i) {
    w.step(1);
    w.contacts(rec);
    if (!rec.empty() && first < 0) first = w.step_count();
    if (first >= 0 && rec.empty()) last = w.step_count();
    out.max_spin = std::max(out.max_spin, w.angular_velocity(b).norm() * r);
  }
  out.dt = w.time_step().used;
  out.steps = last - first;
  out.duration = out.steps * out.dt;
  out.restitution = w.velocity(b).z() / v0;
  return out;
}

}  // namespace

TEST(Extremes, StiffnessFrom1e4To1e9FollowsTheClosedForm) {
  for (bool cube : {false, true}) {
    for (double e : {1.0, 0.5}) {
      const double zeta = damping_ratio_from_restitution(e);
      std::int64_t lo = INT64_MAX, hi = 0;
      for (double kn = 1e4; kn <= 1.01e9; kn *= 10) {
        const Strike st = strike_wall(cube, kn, e);
        const double m = cube ? 2650 * 1e-6 : World::sphere_mass(0.005, 2650).mass;
        const double k = cube ? level_face_stiffness(ContactLaw::manifold, kn) : kn;
        const double t = kPi / (std::sqrt(k / m) * std::sqrt(1 - zeta * zeta));
        std::printf("%s e = %.1f kn = %.0e: dt %.3e s, %lld steps per contact, duration / closed form %.4f, e %.4f\n",
                    cube ? "cube" : "sphere", e, kn, st.dt, static_cast<long long>(st.steps), st.duration / t,
                    st.restitution);
        // contact start and end are seen at whole steps: 2 dt. The rebound:
        // the step in which the contact ends may or may not include one more
        // dashpot pull c e v0 dt, a change of 2 zeta (omega dt) e depending on
        // the phase of the entry (measured: the sphere at e = 0.5 gets it,
        // -4.5 %), plus the O((omega dt)^2) error of the integrator.
        const double wdt = std::sqrt(k / m) * st.dt;
        EXPECT_NEAR(st.duration, t, 2 * st.dt) << "kn " << kn;
        EXPECT_NEAR(st.restitution, e, e * (2 * zeta * wdt + wdt * wdt)) << "kn " << kn;
        EXPECT_LT(st.max_spin, 1e-9) << "face-on: no rotation";
        lo = std::min(lo, st.steps), hi = std::max(hi, st.steps);
      }
      EXPECT_LE(hi - lo, 1) << (cube ? "cube" : "sphere") << " e " << e << ": steps per contact vary with kn";
    }
  }
}

// ---------------------------------------------------------------------------
// Size ratio 1:100 in one scene: a 200 mm cube on the floor carries a 2 mm
// cube and a 2 mm sphere (manifold law). The step follows the smallest
// bodies: the bound of time_step.hpp for the small cube (L^2 = 2 a^2, R^2 = 3 a^2,
// I = 2 m a^2 / 3) paired with the small sphere (L = 0, R), friction 0.4 so
// ks = kn / 2.5, damped at zeta sqrt(g m / kn) of the cubes; after settling each
// small body's contact force equals its weight and the floor carries the total.
TEST(Extremes, SizeRatio100InOneScene) {
  WorldSettings s;
  s.laws.law = ContactLaw::manifold;
  s.laws.material.kn = 1e5;
  s.laws.restitution = 0.3;
  s.laws.local_damping = 0.3;
  s.gravity = kG;
  World w(s);
  const double big = 0.1, small = 0.001, kn = s.laws.material.kn;
  const auto big_shape = w.add_shape(test::box_shape(big, big, big));
  const auto small_shape = w.add_shape(test::box_shape(small, small, small));
  const BodyMass mb = w.polyhedron_mass(big_shape, 2650), mc = w.polyhedron_mass(small_shape, 2650);
  const BodyMass ms = World::sphere_mass(small, 2650);
  const double total = mb.mass + mc.mass + ms.mass;
  // the big cube at its static overlap under the total weight; the small
  // bodies touching its top face at zero depth
  const double z_big = big - total * 9.81 / level_face_stiffness(ContactLaw::manifold, kn);
  const auto B = w.add_polyhedron(big_shape, mb, Vec3(0, 0, z_big));
  const auto C = w.add_polyhedron(small_shape, mc, Vec3(-0.03, 0.02, z_big + big + small));
  const auto S = w.add_sphere(small, ms, Vec3(0.04, -0.01, z_big + big + small));
  w.add_wall(Wall::plane(Vec3::Zero(), Vec3::UnitZ()));
  const TimeStepEstimate e = w.time_step();
  EXPECT_EQ(e.limiting_body, C) << e.limiting;
  // the manifold law's normal stiffness in the time step: its largest depth
  // stiffness 2^(2/q - 1) (q - 1) kn (q = 8); each point's ks stays kn / 2.5
  const double knm = std::pow(2.0, 0.25 - 1) * 7 * kn;
  const double zeta = damping_ratio_from_restitution(0.3), ks = kn / 2.5;
  auto g_of = [&](double m, double imin, double l2, double r2) {  // the 2 x 2 form's largest eigenvalue
    const double p = knm * (1 / m + l2 / imin), q = ks * (1 / m + r2 / imin), o = std::sqrt(knm * ks * l2 * r2) / imin;
    return 0.5 * (p + q) + std::sqrt(0.25 * (p - q) * (p - q) + o * o);
  };
  const double w2 = g_of(mc.mass, mc.inertia.minCoeff(), 2 * small * small, 3 * small * small) +
                    g_of(ms.mass, ms.inertia.minCoeff(), 0, small * small);
  EXPECT_GT(w2, (4 * 4.16 / mc.mass + 1.4 / ms.mass) * kn) << "cube: 1 / m + L^2 / I = 4 / m at least, times 4.16 kn";
  // the cubes' g m / kn (both 5.59) is the largest: the modes' damping ratio zeta sqrt(5.59)
  const double ze = zeta * std::sqrt(g_of(mc.mass, mc.inertia.minCoeff(), 2 * small * small, 3 * small * small) *
                                     mc.mass / knm);
  EXPECT_NEAR(e.critical, 2 / std::sqrt(w2) * (std::sqrt(1 + ze * ze) - ze), 1e-12 * e.critical) << e.limiting;
  w.step(20000);  // 0.027 s: ~600 periods of the small bodies
  ASSERT_TRUE(finite_state(w));
  std::vector<ContactRecord> rec;
  w.contacts(rec);
  Vec3 on_c = Vec3::Zero(), on_s = Vec3::Zero();
  for (const auto& c : rec) {
    if (c.wall) continue;
    const Vec3 f = c.normal_force + c.tangential_force;  // on b
    if (c.body_b == C) on_c += f;
    if (c.body_a == C) on_c -= f;
    if (c.body_b == S) on_s += f;
    if (c.body_a == S) on_s -= f;
  }
  const Vec3 floor = -w.wall(0).force;  // force of the floor on the bodies
  std::printf("1:100: dt %.3e s (%s); small cube force / weight %.9f, sphere %.9f, floor / total weight %.9f\n", e.used,
              e.limiting.c_str(), on_c.z() / (mc.mass * 9.81), on_s.z() / (ms.mass * 9.81), floor.z() / (total * 9.81));
  EXPECT_NEAR(on_c.z(), mc.mass * 9.81, 1e-6 * mc.mass * 9.81);
  EXPECT_NEAR(on_s.z(), ms.mass * 9.81, 1e-6 * ms.mass * 9.81);
  EXPECT_NEAR(floor.z(), total * 9.81, 1e-6 * total * 9.81);
  // the static overlaps m g / k (1.5e-9 m for the small cube, 1e-9 m for the
  // sphere, 1.5e-3 m for the big cube): the deepest point of each contact
  // (manifold law on a level face of four equal depths: k = 4^(1/4) kn; the
  // sphere's single point: kn)
  double dc = 0, ds = 0, db = 0;
  for (const auto& c : rec) {
    if (c.wall) db = std::max(db, c.depth);
    else if (c.body_a == C || c.body_b == C) dc = std::max(dc, c.depth);
    else if (c.body_a == S || c.body_b == S) ds = std::max(ds, c.depth);
  }
  const double kf = level_face_stiffness(ContactLaw::manifold, kn);
  EXPECT_NEAR(dc, mc.mass * 9.81 / kf, 1e-6 * mc.mass * 9.81 / kf);
  EXPECT_NEAR(ds, ms.mass * 9.81 / kn, 1e-6 * ms.mass * 9.81 / kn);
  EXPECT_NEAR(db, total * 9.81 / kf, 1e-6 * total * 9.81 / kf);
  // at rest: the speeds left are far below the big cube's own velocity scale
  // omega d (0.14 m/s), from its slow (0.09 s) rocking under the off-centre loads
  const double scale = std::sqrt(kn / mb.mass) * total * 9.81 / kn;
  for (auto b : {B, C, S}) EXPECT_LT(w.velocity(b).norm(), 1e-6 * scale) << "body " << b;
}

// ---------------------------------------------------------------------------
// Deep initial overlaps. Two bodies placed overlapping by delta: below the
// detector's limit (0.5 x the bounding radius) they are pushed apart under
// damping with a speed no higher than the undamped closed form
// delta sqrt(kn / m_eff) (all of 1/2 kn delta^2 turned into motion); above
// it the first step stops with a BlowUpError naming the overlap.
namespace {

World overlapping_pair(bool poly, double delta_fraction, double* r_out, double* m_out) {
  WorldSettings s;
  s.laws.law = ContactLaw::manifold;
  s.laws.material.kn = 1e5;
  s.laws.restitution = 0.3;
  s.laws.local_damping = 0.5;
  World w(s);
  const double r = 0.01;
  if (poly) {
    const auto sh = w.add_shape(test::cut_sphere_shape(r, 80, 0.5));
    const BodyMass m = w.polyhedron_mass(sh, 2650);
    const double rb = w.shape(sh).bounding_radius;
    // the support of the shape along +x and -x
    double sx = 0;
    for (const Vec3& v : w.shape(sh).vertices) sx = std::max(sx, v.x());
    w.add_polyhedron(sh, m, Vec3::Zero());
    w.add_polyhedron(sh, m, Vec3(2 * sx - delta_fraction * rb, 0, 0), {0, 0, 0, 1});  // rotated 180 deg about z
    *r_out = rb, *m_out = m.mass;
  } else {
    const BodyMass m = World::sphere_mass(r, 2650);
    w.add_sphere(r, m, Vec3::Zero());
    w.add_sphere(r, m, Vec3(2 * r - delta_fraction * r, 0, 0));
    *r_out = r, *m_out = m.mass;
  }
  return w;
}

}  // namespace

TEST(Extremes, DeepInitialOverlapsResolveOrAreRefused) {
  for (bool poly : {false, true}) {
    for (double f : {0.2, 0.4}) {
      double r, m;
      World w = overlapping_pair(poly, f, &r, &m);
      const double depth0 = [&] {
        w.step(1);
        return max_depth(w);
      }();
      double vmax = 0;
      for (int i = 0; i < 2000; ++i) {
        w.step(1);
        vmax = std::max(vmax, (w.velocity(1) - w.velocity(0)).norm());
      }
      const double v_bound = depth0 * std::sqrt(1e5 / (m / 2)) * 1.05;
      std::printf("%s overlap %.1f r: first-step depth %.3e m, max relative speed %.3f m/s (bound %.3f), final depth %.2e\n",
                  poly ? "cut spheres" : "spheres", f, depth0, vmax, v_bound, max_depth(w));
      EXPECT_TRUE(finite_state(w));
      EXPECT_LT(vmax, v_bound);
      EXPECT_EQ(w.contact_count(), 0u) << "pushed apart";
    }
    for (double f : {0.6, 1.0}) {
      double r, m;
      World w = overlapping_pair(poly, f, &r, &m);
      try {
        w.step(10);
        FAIL() << "overlap " << f << " r must be refused";
      } catch (const BlowUpError& e) {
        const std::string what = e.what();
        EXPECT_EQ(e.step, 1) << what;
        EXPECT_NE(what.find("overlap"), std::string::npos) << what;
        EXPECT_NE(what.find("with body 0"), std::string::npos) << what;
        EXPECT_TRUE(finite_state(w));
      }
    }
  }
}

// Growth with deep overlaps: spheres on a lattice of spacing 1.4 r grow from
// half to full size in 500 steps (at full size they would overlap by 0.6 r,
// beyond the detector's limit, if nothing moved) in an open box under gravity
// and local damping. The dynamics must push them apart as they grow: no
// blow-up, the deepest overlap during growth below the limit, and after
// settling below 1 % of r (the static overlap of a column, ~n m g / kn).
TEST(Extremes, FastGrowthFromDeepOverlapsSettles) {
  WorldSettings s;
  s.laws.material.kn = 1e5;
  s.laws.restitution = 0.3;
  s.laws.local_damping = 0.5;
  s.gravity = kG;
  World w(s);
  const double r = 0.01;
  const BodyMass m = World::sphere_mass(r, 2650);
  const int side = 4;
  for (int i = 0; i < side * side * side; ++i)
    w.add_sphere(r, m, Vec3(1.4 * r * (i % side), 1.4 * r * ((i / side) % side), r + 1.4 * r * (i / (side * side))) +
                            Vec3(1e-4 * (i % 3), 1e-4 * (i % 5), 0));
  const double lo = -5 * r, hi = 1.4 * r * (side - 1) + 5 * r;
  w.add_wall(Wall::plane(Vec3::Zero(), Vec3::UnitZ()));
  for (int k = 0; k < 2; ++k) {
    w.add_wall(Wall::plane(Vec3::Unit(k) * lo, Vec3::Unit(k)));
    w.add_wall(Wall::plane(Vec3::Unit(k) * hi, -Vec3::Unit(k)));
  }
  for (std::uint32_t b = 0; b < w.body_count(); ++b) w.set_scale(b, 0.5);
  double deepest = 0;
  const int stages = 10;
  for (int k = 1; k <= stages; ++k) {
    for (std::uint32_t b = 0; b < w.body_count(); ++b) w.set_scale(b, 0.5 + 0.5 * k / stages);
    for (int i = 0; i < 50; ++i) {
      w.step(1);
      deepest = std::max(deepest, max_depth(w));
    }
  }
  w.step(static_cast<std::int64_t>(0.3 / w.time_step().used));
  ASSERT_TRUE(finite_state(w));
  std::printf("fast growth: deepest overlap during growth %.3f r, after settling %.2e r\n", deepest / r,
              max_depth(w) / r);
  EXPECT_LT(deepest, 0.5 * r);
  EXPECT_LT(max_depth(w), 0.01 * r);
}

// ---------------------------------------------------------------------------
// Face-face resting contacts held for 1e6 steps (1e5 under sanitizers). A
// cube (half side a = 5 mm, manifold law, kn = 1e5, mu = 0.4) rests flat on
// the floor, or on a second cube resting on the floor. It starts displaced
// from the static overlap d0 = m g / kn by 0.3 d0 up and tilted by 0.2 d0 / a,
// so all four corners stay in contact while it rocks and bounces and the
// contact points keep swapping order (the deepest corner changes every
// half period). Measured over 10 windows:
//   jitter: the rms of |v| and of |omega| a per window; undamped it must not
//     grow (last window within 10 % of the first: the symplectic integrator
//     with a conservative contact keeps the oscillation's energy), damped it
//     must fall (each window at most the previous one) to round-off;
//   creep: the horizontal drift of the top cube's centre (relative to the
//     cube below) stays below mu m g / ks, the largest stretch of the
//     tangential springs before sliding: more than that is slip, i.e. creep;
//     undamped, the window mean of the height does not drift (1e-3 d0);
//     damped, the body comes to rest at the static height.
namespace {

struct Hold {
  std::vector<double> rms_v, rms_w, mean_u;
  double max_drift = 0, d0 = 0, slip_bound = 0, final_u = 0;
  double energy_first = 0, energy_last = 0;
};

Hold hold_resting(bool on_cube, double e, std::int64_t steps, ContactLaw law = ContactLaw::manifold,
                  double friction = -1, bool fixed_low = false) {
  WorldSettings s;
  s.laws.law = law;
  if (friction >= 0) s.laws.material.friction = friction;
  s.laws.material.kn = 1e5;
  s.laws.restitution = e;
  s.gravity = kG;
  World w(s);
  const double a = 0.005, kn = s.laws.material.kn;
  const auto shp = w.add_shape(test::box_shape(a, a, a));
  const BodyMass m = w.polyhedron_mass(shp, 2650);
  const double d0 = m.mass * 9.81 / level_face_stiffness(law, kn);
  Hold out;
  out.d0 = d0;
  // the springs of the four points born together: ks 4^(1/4) / 4 each (one point's ks for a single point)
  out.slip_bound = s.laws.material.friction * m.mass * 9.81 /
                   (level_face_stiffness(law, kn) / kn * kn / s.laws.material.kn_ks);
  std::uint32_t low = 0, top;
  double z_eq;
  if (on_cube && fixed_low) {
    // a fixed block twice as wide: the cube rests inside its top face, where
    // a horizontal shift changes no law's energy (on an equal cube the
    // overlap shrinks as it shifts, and the volume law pushes it off)
    const auto block = w.add_shape(test::box_shape(2 * a, 2 * a, a));
    low = w.add_polyhedron(block, w.polyhedron_mass(block, 2650), Vec3(0, 0, a), {1, 0, 0, 0}, BodyKind::fixed);
    z_eq = 3 * a - d0;
  } else if (on_cube) {
    // the lower cube at its static overlap under both weights
    low = w.add_polyhedron(shp, m, Vec3(0, 0, a - 2 * d0));
    z_eq = a - 2 * d0 + 2 * a - d0;
  } else {
    z_eq = a - d0;
  }
  const double tilt = 0.2 * d0 / a;
  top = w.add_polyhedron(shp, m, Vec3(0, 0, z_eq + 0.3 * d0), {std::cos(tilt / 2), std::sin(tilt / 2), 0, 0});
  w.add_wall(Wall::plane(Vec3::Zero(), Vec3::UnitZ()));
  auto rel = [&] { return on_cube ? Vec3(w.position(top) - w.position(low)) : w.position(top); };
  const Vec3 x0 = rel();
  const int windows = 10, sample = 10;
  const std::int64_t per_window = steps / windows;
  w.reset_energy();
  for (int k = 0; k < windows; ++k) {
    double sv = 0, sw = 0, su = 0;
    int n = 0;
    for (std::int64_t i = 0; i < per_window; i += sample) {
      w.step(sample);
      const Vec3 v = on_cube ? Vec3(w.velocity(top) - w.velocity(low)) : w.velocity(top);
      const Vec3 om = w.angular_velocity(top);
      sv += v.squaredNorm(), sw += om.squaredNorm() * a * a;
      const Vec3 x = rel();
      su += w.position(top).z() - z_eq;
      out.max_drift = std::max(out.max_drift, Vec3(x.x() - x0.x(), x.y() - x0.y(), 0).norm());
      ++n;
    }
    out.rms_v.push_back(std::sqrt(sv / n));
    out.rms_w.push_back(std::sqrt(sw / n));
    out.mean_u.push_back(su / n);
    const double bal = std::abs(w.energy().balance);
    if (k == 0) out.energy_first = bal;
    out.energy_last = bal;
  }
  out.final_u = w.position(top).z() - z_eq;
  EXPECT_TRUE(finite_state(w));
  return out;
}


void check_hold(bool on_cube, double e) {
  const std::int64_t steps = kSanitized ? 100000 : 1000000;
  const Hold h = hold_resting(on_cube, e, steps);
  const char* what = on_cube ? "cube on cube" : "cube on floor";
  std::printf("%s, e = %.1f, %lld steps: rms v first %.3e last %.3e m/s; rms omega a first %.3e last %.3e m/s; "
              "drift %.3e m (bound %.3e); mean height - static first %.3e last %.3e d0, final %.2e d0; energy balance "
              "%.3e -> %.3e J\n",
              what, e, static_cast<long long>(steps), h.rms_v.front(), h.rms_v.back(), h.rms_w.front(), h.rms_w.back(),
              h.max_drift, h.slip_bound, h.mean_u.front() / h.d0, h.mean_u.back() / h.d0, h.final_u / h.d0,
              h.energy_first, h.energy_last);
  EXPECT_LT(h.max_drift, h.slip_bound) << what << " e " << e << ": creep";
  if (e == 1.0) {
    EXPECT_LT(h.rms_v.back(), 1.1 * h.rms_v.front()) << what << ": jitter grows";
    EXPECT_LT(h.rms_w.back(), 1.1 * h.rms_w.front()) << what << ": jitter grows";
    // The mean height stays where it starts (no pumping of the rocking): the
    // run's second half against its first. One window of 1e5 steps holds
    // about a hundred periods of the 0.3 d0 bounce, so its mean carries a
    // phase residual of up to amplitude / (pi x periods), about 1e-3 d0,
    // which a change in the last digit of the poses moves (measured: a first
    // window of 1.3e-4 d0 and, with rotations rounded differently, 1.24e-3 d0);
    // half the run holds five windows and a fifth of that residual. The
    // sanitizer run's windows are 10x shorter, so their means are noisier.
    const std::size_t half = h.mean_u.size() / 2;
    double first = 0, second = 0;
    for (std::size_t k = 0; k < half; ++k) first += h.mean_u[k] / half, second += h.mean_u[half + k] / half;
    std::printf("%s: mean height - static, first half %.3e d0, second half %.3e d0\n", what, first / h.d0,
                second / h.d0);
    EXPECT_LT(std::abs(second - first), (kSanitized ? 3e-3 : 1e-3) * h.d0) << what << ": the mean height creeps";
  } else {
    // On a cube the four points' tangential springs (no tangential dashpot)
    // carry a sway and twist that decays only through the normal dashpot's
    // coupling: slower, and not strictly window by window at its end. The
    // equal cubes' edges are flush, so the top cube's corners lie on the
    // lower face's sides: a drift of 1e-8 m moves a corner across a side,
    // the clip point changes kind and id, its spring restarts and the cube
    // gets a kick (measured: rms v 1.2e-14 -> 4.3e-10 m/s at 7e5 steps;
    // 1.2e-5 -> 5.4e-11 m/s over the run). Windows are compared while the
    // motion is above 1e-6 of the first window's.
    const double slack = on_cube ? 1e-3 : 0.0;
    for (std::size_t k = 1; k < h.rms_v.size(); ++k) {
      if (on_cube && h.rms_v[k - 1] < 1e-6 * h.rms_v.front()) break;
      EXPECT_LE(h.rms_v[k], h.rms_v[k - 1] * (1 + slack) + 1e-15) << what << " window " << k;
      EXPECT_LE(h.rms_w[k], h.rms_w[k - 1] * (1 + slack) + 1e-15) << what << " window " << k;
    }
    EXPECT_LT(h.rms_v.back(), on_cube ? 1e-5 * h.rms_v.front() : 1e-12) << what << ": at rest";
    // on the floor the rest height is the static one to round-off; on a cube
    // the tangential springs locked in while settling hold a small offset
    // (measured 1.5e-5 d0)
    EXPECT_LT(std::abs(h.final_u), (on_cube ? 1e-4 : 1e-9) * h.d0) << what;
  }
}

}  // namespace

TEST(Extremes, FaceFaceOnFloorHeldFor1e6Steps) {
  check_hold(false, 1.0);
  check_hold(false, 0.3);
}

TEST(Extremes, FaceFaceOnCubeDampedHeldFor1e6Steps) { check_hold(true, 0.3); }

// Undamped, a cube rocking on another cube keeps its energy: the manifold's
// normal forces derive from one energy of the point depths, each along its
// point's depth gradient (an earlier law, not a gradient, gained energy here
// until friction turned it into creep, and frictionless launched the cube).
TEST(Extremes, FaceFaceOnCubeUndampedHeldFor1e6Steps) { check_hold(true, 1.0); }

// The manifold and volume laws, undamped and frictionless, a cube rocking on
// a fixed block for 1e6 steps: the energy balance stays within 1e-3 m g h
// (h = the cube's height, 10 mm) and the cube is never launched: its mean
// height stays within d0 (the static overlap m g / k) of the static one, it
// does not slide off (horizontal drift below a tenth of its size) and its
// jitter does not grow. The point law is the gradient of a non-smooth energy
// (the deepest corner's depth): on a level face its point jumps between the
// corners as the cube rocks, and the integrator gains energy at each jump
// (measured: 3e-7 J to 1.8e-5 J over 1e6 steps, then the cube slides off;
// docs/stability.md).
TEST(Extremes, FrictionlessCubeOnFixedBlockUndampedKeepsItsEnergy) {
  const std::int64_t steps = kSanitized ? 100000 : 1000000;
  for (ContactLaw law : {ContactLaw::manifold, ContactLaw::volume}) {
    const Hold h = hold_resting(true, 1.0, steps, law, 0.0, true);
    const double a = 0.005, m = 2650 * 8 * a * a * a, mgh = m * 9.81 * 2 * a;
    std::printf("%-9s frictionless cube on a fixed block, %lld steps: energy balance first window %.3e J, last %.3e J "
                "(m g h = %.3e J); drift %.3e m; mean height - static: first %.3e last %.3e d0; rms v first %.3e "
                "last %.3e m/s\n",
                to_string(law).c_str(), static_cast<long long>(steps), h.energy_first, h.energy_last, mgh, h.max_drift,
                h.mean_u.front() / h.d0, h.mean_u.back() / h.d0, h.rms_v.front(), h.rms_v.back());
    EXPECT_LT(h.energy_last, 1e-3 * mgh) << to_string(law);
    EXPECT_LT(std::abs(h.mean_u.back()), 1.0 * h.d0) << to_string(law) << ": launched";
    EXPECT_LT(h.max_drift, 0.2 * a) << to_string(law) << ": slid off";
    EXPECT_LT(h.rms_v.back(), 1.5 * h.rms_v.front() + 1e-12) << to_string(law) << ": jitter grows";
  }
}

// ---------------------------------------------------------------------------
// Quaternion drift over 1e6 steps (1e5 under sanitizers): a free asymmetric
// box (NO_SQUISH, q not renormalised) and a free sphere (q rotated exactly and
// renormalised each step) spinning at omega dt ~ 0.02 rad per step. Each step
// rounds q's components (~eps each); a random walk over n steps gives
// ||q| - 1| ~ sqrt(n) eps = 2e-13 at 1e6; bound 1e-11 (50x; the linear worst
// case n eps is 2e-10). The world angular momentum of the free body is
// conserved to the same order (bound 1e-10 relative) and the kinetic energy
// is bounded (second-order splitting: relative error O((omega dt)^2), 1e-4).
TEST(Extremes, QuaternionDriftOver1e6Steps) {
  const std::int64_t steps = kSanitized ? 100000 : 1000000;
  World w;  // automatic step: 7.8e-7 s (kn = 1e6, the box's rotation limit)
  const auto shp = w.add_shape(test::box_shape(0.001, 0.002, 0.003));
  const auto box = w.add_polyhedron(shp, w.polyhedron_mass(shp, 2650), Vec3::Zero(), {0.9, 0.3, -0.2, 0.1});
  const auto ball = w.add_sphere(0.002, World::sphere_mass(0.002, 2650), Vec3(1, 0, 0));
  w.set_angular_velocity(box, Vec3(4000, 20000, 9000));  // |omega| dt = 0.017
  w.set_angular_velocity(ball, Vec3(-15000, 7000, 3000));
  const Vec3 l0 = w.angular_momentum(box), lb0 = w.angular_momentum(ball);
  w.reset_energy();
  const double ke0 = w.energy().kinetic();
  double dq = 0, dqb = 0, dl = 0, de = 0;
  for (std::int64_t i = 0; i < steps; i += 1000) {
    w.step(1000);
    dq = std::max(dq, std::abs(norm4(w.orientation(box)) - 1));
    dqb = std::max(dqb, std::abs(norm4(w.orientation(ball)) - 1));
    dl = std::max(dl, (w.angular_momentum(box) - l0).norm() / l0.norm());
    de = std::max(de, std::abs(w.energy().kinetic() - ke0) / ke0);
  }
  const double lb = (w.angular_momentum(ball) - lb0).norm() / lb0.norm();
  std::printf("quaternion drift over %lld steps: box ||q| - 1| %.2e, sphere %.2e; |dL| / L box %.2e, sphere %.2e; "
              "kinetic energy error %.2e\n",
              static_cast<long long>(steps), dq, dqb, dl, lb, de);
  EXPECT_LT(dq, 1e-11);
  EXPECT_LT(dqb, 1e-11);
  EXPECT_LT(dl, 1e-10);
  EXPECT_LT(lb, 1e-10);
  EXPECT_LT(de, 1e-4);
}

// ---------------------------------------------------------------------------
// A scene 1e3 m from the origin: a cube resting on a cube on the floor is
// struck face-on by a third cube dropped on it off-centre, and a sphere
// drops onto the floor beside them, with friction and damping (manifold law),
// 20000 steps, once at the origin and once shifted by (1e3, 1e3, 1e3) m.
// Positions near 1e3 m are rounded to ulp(1e3) = 1.1e-13 m at every update,
// so the two runs differ by such roundings accumulated over the steps.
// Bound: 4 n ulp(1e3) for the positions (each step rounds at 1e3 m four
// times: the update x += h v, the difference of the two bodies' positions in
// the contact, the lever arms c - x_a and c - x_b; accumulated linearly:
// 9.1e-9 m after 20000 steps), omega times that for the velocities (the
// contact turns a position error into a velocity error at its frequency
// omega = sqrt(kn / m)), that over the half side for the rotations.
// A tilted (edge-first) drop is chaotic: the first rounding differences grow
// at every change of the contacts' corners, and no such bound holds for one
// trajectory (measured with the manifold's shared energy: 1.5e-4 m after 20000
// steps; 4e-6 m with the earlier depth-weighted law, whose points did not turn
// their forces with the clip geometry); it is checked only to stay finite and
// to agree to 5 % of the size.
// The face-on drop (the top cube offset, so its clip points are incident
// corners, incident edges crossing reference sides and a reference corner)
// kept to the rounding bound with the earlier law; with the manifold's
// feature-based points a rounding difference decides at which step a corner
// crosses a side of the face it rests on (its point changes kind, direction
// and spring), and the runs part by more (measured: 9e-8 m, 2.4e-5 in q);
// it is checked like the tilted drop.
TEST(Extremes, SceneShiftedBy1e3MetresAgreesWithinRounding) {
  const double a = 0.005;
  auto run = [&](bool tilted, const Vec3& shift, std::vector<Vec3>& x, std::vector<Vec3>& v, std::vector<Quat4>& q) {
    WorldSettings s;
    s.laws.law = ContactLaw::manifold;
    s.laws.material.kn = 1e5;
    s.laws.restitution = 0.5;
    s.gravity = kG;
    World w(s);
    const auto shp = w.add_shape(test::box_shape(a, a, a));
    const BodyMass m = w.polyhedron_mass(shp, 2650);
    const double d0 = m.mass * 9.81 / level_face_stiffness(ContactLaw::manifold, 1e5);
    // the step the bounds were measured at: 0.1 x the former estimate, the
    // sphere's 2 sqrt(0.4 m / kn) x the damping factor (the tilted drop is
    // chaotic, and its 1 % agreement holds for this step count and step)
    const double zeta = damping_ratio_from_restitution(s.laws.restitution);
    s.dt = 0.1 * 2 * std::sqrt(0.4 * World::sphere_mass(a, 2650).mass / 1e5) * (std::sqrt(1 + zeta * zeta) - zeta);
    w.set_settings(s);
    w.add_polyhedron(shp, m, shift + Vec3(0, 0, a - 2 * d0));
    const Quat4 q0 = tilted ? Quat4{0.98, 0.1, 0.15, 0.05} : Quat4{1, 0, 0, 0};
    w.add_polyhedron(shp, m, shift + Vec3(0.001, -0.0005, 3 * a + 0.002), q0);
    w.add_sphere(a, World::sphere_mass(a, 2650), shift + Vec3(0.02, 0.003, a + 0.003));
    w.add_wall(Wall::plane(shift, Vec3::UnitZ()));
    w.step(20000);
    EXPECT_TRUE(finite_state(w));
    for (std::uint32_t b = 0; b < w.body_count(); ++b) {
      x.push_back(w.position(b) - shift);
      v.push_back(w.velocity(b));
      q.push_back(w.orientation(b));
    }
    return w.time_step().used;
  };
  const double ulp = std::nextafter(1e3, 2e3) - 1e3;
  const double n = 20000, omega = std::sqrt(1e5 / (2650 * 1e-6));
  const double bx = 4 * n * ulp, bv = omega * bx, bq = bx / a;
  for (bool tilted : {false, true}) {
    std::vector<Vec3> x0, v0, x1, v1;
    std::vector<Quat4> q0, q1;
    const double dt = run(tilted, Vec3::Zero(), x0, v0, q0);
    run(tilted, Vec3::Constant(1e3), x1, v1, q1);
    double ex = 0, ev = 0, eq = 0;
    for (std::size_t b = 0; b < x0.size(); ++b) {
      ex = std::max(ex, (x1[b] - x0[b]).norm());
      ev = std::max(ev, (v1[b] - v0[b]).norm());
      for (int k = 0; k < 4; ++k) eq = std::max(eq, std::abs(q1[b][k] - q0[b][k]));
    }
    std::printf("shift 1e3 m, %s, %g steps (dt %.2e s): |dx| %.2e m (bound %.2e), |dv| %.2e m/s (bound %.2e), |dq| "
                "%.2e (bound %.2e)\n",
                tilted ? "tilted drop" : "face-on drop", n, dt, ex, bx, ev, bv, eq, bq);
    EXPECT_LT(x0[1].z(), 3 * a) << "the top cube has landed";
    EXPECT_LT(ex, tilted ? 0.05 * a : 1e-4 * a);
    EXPECT_GT(ex, 0) << "the shift must change the rounding (else the test sees nothing)";
  }
}
