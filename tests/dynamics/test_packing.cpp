// Many-body checks: determinism, copies and checkpoints, growth, a cut-sphere
// particle coming to rest on a face, energy drift of each law.
#include <gtest/gtest.h>

#include <cstring>

#include "dyn_fixtures.hpp"
#include "polydem/util/random.hpp"

using namespace polydem;

namespace {

// n cut-sphere particles (a few distinct shapes) on a jittered lattice above
// the floor of a box of five walls, random orientations, under gravity.
World falling_box(int n, int threads, ContactLaw law, std::uint64_t seed = 7, double persist = 0) {
  WorldSettings s;
  s.manifold.hold_fraction = persist;
  s.laws.law = law;
  s.laws.material.kn = 1e5;
  s.laws.restitution = 0.5;
  s.laws.local_damping = 0.1;
  s.gravity = Vec3(0, 0, -9.81);
  s.threads = threads;
  World w(s);
  const double r = 0.01;
  std::uint32_t shapes[3];
  for (int k = 0; k < 3; ++k) shapes[k] = w.add_shape(test::cut_sphere_shape(r * (0.8 + 0.2 * k), 40 + 10 * k, 0.4 + 0.1 * k));
  Random rng(seed);
  const int side = 4;
  for (int i = 0; i < n; ++i) {
    const int ix = i % side, iy = (i / side) % side, iz = i / (side * side);
    const Vec3 x(0.025 * ix + 0.002 * rng.uniform(), 0.025 * iy + 0.002 * rng.uniform(), 0.012 + 0.022 * iz);
    Quat4 q{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
    const auto sh = shapes[i % 3];
    w.add_polyhedron(sh, w.polyhedron_mass(sh, 2650), x, q);
  }
  const double lo = -0.015, hi = 0.025 * (side - 1) + 0.015;
  w.add_wall(Wall::plane(Vec3(0, 0, 0), Vec3::UnitZ(), 0.4));
  w.add_wall(Wall::plane(Vec3(lo, 0, 0), Vec3::UnitX()));
  w.add_wall(Wall::plane(Vec3(hi, 0, 0), -Vec3::UnitX()));
  w.add_wall(Wall::plane(Vec3(0, lo, 0), Vec3::UnitY()));
  w.add_wall(Wall::plane(Vec3(0, hi, 0), -Vec3::UnitY()));
  return w;
}

bool same_state(const World& a, const World& b) {
  if (a.body_count() != b.body_count()) return false;
  for (std::uint32_t i = 0; i < a.body_count(); ++i) {
    const Vec3 xa = a.position(i), xb = b.position(i), va = a.velocity(i), vb = b.velocity(i);
    const Quat4 qa = a.orientation(i), qb = b.orientation(i);
    if (std::memcmp(xa.data(), xb.data(), 24) || std::memcmp(va.data(), vb.data(), 24) ||
        std::memcmp(qa.data(), qb.data(), 32))
      return false;
  }
  return true;
}

}  // namespace

TEST(Determinism, BitwiseSameForSameInputAndAcrossThreadCounts) {
  World a = falling_box(32, 2, ContactLaw::manifold);
  World b = falling_box(32, 2, ContactLaw::manifold);
  World c = falling_box(32, 1, ContactLaw::manifold);
  // until the layers touch (not scaled: the test must exercise contacts),
  // then 0.03 s more (scaled by POLYDEM_TEST_SCALE)
  std::int64_t steps = 0;
  while (a.contact_count() <= 4 && steps < 200000) a.step(100), steps += 100;
  ASSERT_GT(a.contact_count(), 4u);  // particles are touching: the test exercises contacts
  steps += static_cast<std::int64_t>(0.03 / a.time_step().used * test::test_scale());
  a.step(steps - a.step_count());
  b.step(steps);
  c.step(steps);
  EXPECT_GT(a.contact_count(), 0u);
  EXPECT_TRUE(same_state(a, b));
  EXPECT_TRUE(same_state(a, c)) << "the reduction order does not depend on the thread count";
}

// Held manifolds (ManifoldSettings::hold_fraction) change nothing of that:
// each slot's hold is its own state, decided from its own bodies' poses.
TEST(Determinism, HeldManifoldsBitwiseAcrossThreadCountsAndThroughSaveRestore) {
  World a = falling_box(32, 2, ContactLaw::manifold, 7, 0.05);
  World c = falling_box(32, 1, ContactLaw::manifold, 7, 0.05);
  std::int64_t steps = 0;
  while (a.contact_count() <= 8 && steps < 200000) a.step(100), steps += 100;
  ASSERT_GT(a.contact_count(), 8u);
  steps += static_cast<std::int64_t>(0.02 / a.time_step().used * test::test_scale());
  a.step(steps - a.step_count());
  c.step(steps);
  EXPECT_GT(a.profile().held, 0u) << "no manifold was held: not a test of holding";
  EXPECT_TRUE(same_state(a, c));
  const std::vector<std::byte> bytes = a.save();
  World restored;
  restored.restore(bytes);
  const int more = static_cast<int>(500 * test::test_scale());
  a.step(more);
  restored.step(more);
  EXPECT_TRUE(same_state(a, restored)) << "the holds are part of the saved state";
}

TEST(Determinism, CopyAndSaveRestoreContinueBitwise) {
  const int steps = static_cast<int>(800 * test::test_scale());
  World a = falling_box(32, 2, ContactLaw::manifold);
  a.step(steps);
  World copy = a;
  const std::vector<std::byte> bytes = a.save();
  World restored;
  restored.restore(bytes);
  a.step(steps);
  copy.step(steps);
  restored.step(steps);
  EXPECT_TRUE(same_state(a, copy));
  EXPECT_TRUE(same_state(a, restored));
  EXPECT_EQ(a.energy().friction_dissipated, restored.energy().friction_dissipated);
  std::vector<std::byte> bad = bytes;
  bad.resize(bad.size() / 2);
  EXPECT_THROW(restored.restore(bad), std::invalid_argument);
  // a buffer from a build whose layout differs (here: its layout code
  // altered, bytes 8-15 after the magic) is refused, not read shifted
  std::vector<std::byte> other = bytes;
  other[8] ^= std::byte{1};
  try {
    restored.restore(other);
    ADD_FAILURE() << "restored a World of another layout";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not a World saved by this build"), std::string::npos) << e.what();
  }
}

// Spheres on a lattice closer than their final diameter grow from half size
// to full size (radius expansion) under local damping in a closed box; the
// largest overlap at the end stays below 1 % of the radius.
TEST(Growth, RadiusExpansionReachesScaleWithoutLargeOverlaps) {
  WorldSettings s;
  s.laws.material.kn = 1e5;
  s.laws.restitution = 0.5;
  s.laws.local_damping = 0.5;
  s.gravity = Vec3(0, 0, -9.81);
  World w(s);
  const double r = 0.01;
  const BodyMass m = World::sphere_mass(r, 2650);
  const int side = 4;
  for (int i = 0; i < side * side * side; ++i)
    w.add_sphere(r, m, Vec3(1.9 * r * (i % side), 1.9 * r * ((i / side) % side), 1.9 * r * (i / (side * side))) +
                            Vec3(1e-4 * (i % 3), 1e-4 * (i % 5), 0));
  const double lo = -2 * r, hi = 1.9 * r * (side - 1) + 2 * r;
  for (int k = 0; k < 3; ++k) {
    w.add_wall(Wall::plane(Vec3::Unit(k) * lo, Vec3::Unit(k)));
    w.add_wall(Wall::plane(Vec3::Unit(k) * hi, -Vec3::Unit(k)));
  }
  const int stages = 50;
  for (int k = 0; k <= stages; ++k) {
    const double sc = 0.5 + 0.5 * k / stages;
    for (std::uint32_t b = 0; b < w.body_count(); ++b) w.set_scale(b, sc);
    w.step(200);
  }
  w.step(4000);
  EXPECT_DOUBLE_EQ(w.sphere_radius(0), r);
  EXPECT_NEAR(w.mass(0), m.mass, 1e-12 * m.mass);
  std::vector<ContactRecord> rec;
  w.contacts(rec);
  double max_depth = 0;
  for (const auto& c : rec) max_depth = std::max(max_depth, c.depth);
  EXPECT_GT(rec.size(), 0u);
  EXPECT_LT(max_depth, 0.01 * r);
}

class CutSphereDrop : public ::testing::TestWithParam<ContactLaw> {};

// Dropped with damping, a cut sphere comes to rest on its flat face (the
// face's outward normal points down). Without damping and friction the
// total energy drifts by less than the stated bound over the bounces.
TEST_P(CutSphereDrop, RestsOnAFaceAndUndampedEnergyBounded) {
  const double r = 0.01;
  {
    WorldSettings s;
    s.laws.law = GetParam();
    s.laws.material.kn = 1e5;
    s.laws.restitution = 0.3;
    s.laws.local_damping = 0.3;
    s.gravity = Vec3(0, 0, -9.81);
    World w(s);
    const auto sh = w.add_shape(test::cut_sphere_shape(r, 80, 0.3));
    const auto b = w.add_polyhedron(sh, w.polyhedron_mass(sh, 2650), Vec3(0, 0, 0.02), {0.9, 0.3, 0.2, 0.1});
    w.add_wall(Wall::plane(Vec3::Zero(), Vec3::UnitZ(), 0.4));
    // volume: curved contacts are soft (stiffness kn (A / A_ref)^2 with A
    // the small contact area), so the rocking dies out more slowly
    const double settle = GetParam() == ContactLaw::volume ? 2.0 : 0.6;
    w.step(static_cast<int>(settle / w.time_step().used));
    EXPECT_LT(w.velocity(b).norm(), 1e-4);
    // lowest face normal
    const ConvexShape& shp = w.shape(sh);
    double best = 1;
    for (const auto& pl : shp.face_planes) best = std::min(best, (w.pose(b).rotation * pl.normal).z());
    // volume: the resultant passes through the overlap's line of action, not
    // a vertex set, and the body rests measurably tilted (0.011 rad measured;
    // no closed form derived yet), still on the cut face
    const double tilt = GetParam() == ContactLaw::volume ? 2e-4 : 1e-6;
    EXPECT_LT(best, -1 + tilt) << "rests on a face";
  }
  {
    WorldSettings s;
    s.laws.law = GetParam();
    s.laws.material.kn = 1e5;
    s.laws.material.friction = 0;
    s.gravity = Vec3(0, 0, -9.81);
    World w(s);
    const auto sh = w.add_shape(test::cut_sphere_shape(r, 80, 0.3));
    w.add_polyhedron(sh, w.polyhedron_mass(sh, 2650), Vec3(0, 0, 0.02), {0.9, 0.3, 0.2, 0.1});
    w.add_wall(Wall::plane(Vec3::Zero(), Vec3::UnitZ(), 0.0));
    // the step this bound was set at: 0.1 x 2 sqrt(I_min / (kn r^2)), r the
    // bounding radius (the former rotation estimate); the point and manifold
    // laws' drift grows with the step (0.12 of m g h at 1.15 x this)
    const double rb = w.bounding_radius(0);
    s.dt = 0.2 * std::sqrt(w.inertia(0).minCoeff() / (s.laws.material.kn * rb * rb));
    w.set_settings(s);
    w.reset_energy();
    const double e0 = w.energy().mechanical() + 2650 * 0;  // potential reference is z = 0
    const double scale = 9.81 * w.mass(0) * 0.02;           // m g h of the drop
    double worst = 0;
    for (int i = 0; i < 40; ++i) {
      w.step(static_cast<int>(0.01 / w.time_step().used));
      worst = std::max(worst, std::abs(w.energy().balance));
    }
    (void)e0;
    // bound: 5 % of m g h over 0.4 s of bouncing at that step
    EXPECT_LT(worst, 0.05 * scale) << "law " << to_string(GetParam());
    RecordProperty("energy_drift_fraction", std::to_string(worst / scale));
    std::printf("law %s: undamped energy drift %.3g of m g h\n", to_string(GetParam()).c_str(), worst / scale);
  }
}
INSTANTIATE_TEST_SUITE_P(Laws, CutSphereDrop, ::testing::Values(ContactLaw::point, ContactLaw::manifold, ContactLaw::volume));

// The Verlet list's two searches (WorldSettings::pair_search) give the same
// candidate pairs (every pair whose inflated boxes overlap, sorted), so a run
// is the same bit for bit whichever finds them: 600 polydisperse spheres
// poured into a box at 5 g, 5,000 steps (tens of list rebuilds), sort-and-sweep
// on one thread against the Embree BVH on one and on two threads.
TEST(Packing, PairSearchesGiveTheSameRunBitForBit) {
  auto run = [](PairSearch search, int threads) {
    WorldSettings s;
    s.pair_search = search;
    s.threads = threads;
    s.laws.material.kn = 1e5;
    s.laws.restitution = 0.5;
    s.laws.local_damping = 0.1;
    s.gravity = Vec3(0, 0, -49.05);
    World w(s);
    Random rng(11);
    const int side = 10;
    for (int i = 0; i < 600; ++i) {
      const double r = 0.003 * std::exp(std::log(2.0) * rng.uniform());
      const Vec3 x(0.0125 * (i % side) + 0.0005 * rng.uniform(), 0.0125 * ((i / side) % side) + 0.0005 * rng.uniform(),
                   0.007 + 0.0125 * (i / (side * side)));
      w.add_sphere(r, World::sphere_mass(r, 2650), x);
      w.set_velocity(static_cast<std::uint32_t>(i), Vec3(rng.uniform() - 0.5, rng.uniform() - 0.5, -1) * 0.2);
    }
    w.add_wall(Wall::plane(Vec3(0, 0, 0), Vec3::UnitZ(), 0.4));
    w.add_wall(Wall::plane(Vec3(-0.007, 0, 0), Vec3::UnitX()));
    w.add_wall(Wall::plane(Vec3(0.12, 0, 0), -Vec3::UnitX()));
    w.add_wall(Wall::plane(Vec3(0, -0.007, 0), Vec3::UnitY()));
    w.add_wall(Wall::plane(Vec3(0, 0.12, 0), -Vec3::UnitY()));
    w.step(5000);
    return w;
  };
  const World sweep = run(PairSearch::sort_and_sweep, 1);
  EXPECT_GT(sweep.contact_count(), 150u);  // piled: 228 touching pairs here
  EXPECT_GE(sweep.profile().list_rebuilds, 5u);
  EXPECT_TRUE(same_state(sweep, run(PairSearch::bvh, 1)));
  EXPECT_TRUE(same_state(sweep, run(PairSearch::bvh, 2)));
}
