// The Broadphase (Embree BVH, sort-and-sweep, brute force) against brute
// force over the same float boxes, the Verlet property against exact
// overlaps of the tight double boxes, and the skip / refit / rebuild policy.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <limits>

#include "broadphase_scenes.hpp"
#include "polydem/contact/broadphase.hpp"
#include "polydem/contact/brute_force_pairs.hpp"

using namespace polydem;

namespace {

std::vector<BodyPair> brute_force(std::span<const FloatBox> boxes) {
  std::vector<BodyPair> out;
  brute_force_pairs(boxes, out);
  return out;
}

std::vector<BodyPair> as_vector(std::span<const BodyPair> p) { return {p.begin(), p.end()}; }

// Pairs whose tight (un-inflated) boxes overlap, in double precision.
std::vector<BodyPair> tight_overlaps(const BodyBounds& b) {
  std::vector<BodyPair> out;
  std::vector<Vec3> lo(b.size()), hi(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) b.get(i, lo[i], hi[i]);
  for (std::size_t i = 0; i < b.size(); ++i)
    for (std::size_t j = i + 1; j < b.size(); ++j)
      if (overlaps(lo[i], hi[i], lo[j], hi[j])) out.push_back({std::uint32_t(i), std::uint32_t(j)});
  return out;
}

bool is_subset(const std::vector<BodyPair>& small, std::span<const BodyPair> big) {
  return std::includes(big.begin(), big.end(), small.begin(), small.end());
}

bool canonical(std::span<const BodyPair> p) {
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (p[k].first >= p[k].second) return false;
    if (k > 0 && !(p[k - 1] < p[k])) return false;
  }
  return true;
}

BroadphaseSettings settings_for(BroadphaseMethod m, double skin) {
  BroadphaseSettings s;
  s.method = m;
  s.skin = skin;
  return s;
}

struct SceneParam {
  double size_ratio;
  double solid_fraction;
  std::size_t n;
};

}  // namespace

class BroadphaseVsBruteForce : public ::testing::TestWithParam<SceneParam> {};

TEST_P(BroadphaseVsBruteForce, EmbreeEqualsBruteForceAcrossRefitAndRebuild) {
  const SceneParam p = GetParam();
  test::SphereSet s = test::random_spheres(p.n, p.size_ratio, p.solid_fraction, 21);
  BroadphaseSettings cfg = settings_for(BroadphaseMethod::embree_bvh, 0.1 * s.min_radius);
  cfg.max_refits = 1000;
  cfg.rebuild_drift = 1e9;  // refit whatever the drift: exercises loose trees
  Broadphase bp(cfg);
  Random rng(22);

  ASSERT_EQ(bp.update(s.bounds()), BroadphaseAction::rebuilt);
  ASSERT_FALSE(bp.pairs().empty());
  ASSERT_EQ(as_vector(bp.pairs()), brute_force(bp.inflated_boxes()));

  for (int step = 0; step < 3; ++step) {
    // A few bodies jump far (stretching the refitted tree), all jiggle.
    for (int k = 0; k < 20; ++k) {
      const std::size_t i = rng.below(p.n);
      s.centres[i] = s.centres[rng.below(p.n)] + Vec3::Constant(0.5 * s.radii[i]);
    }
    test::jiggle(s, s.min_radius, rng);
    ASSERT_EQ(bp.update(s.bounds()), BroadphaseAction::refit) << "step " << step;
    ASSERT_EQ(as_vector(bp.pairs()), brute_force(bp.inflated_boxes())) << "after refit, step " << step;
    ASSERT_TRUE(is_subset(tight_overlaps(s.bounds()), bp.pairs()));
  }
  bp.invalidate();
  ASSERT_EQ(bp.update(s.bounds()), BroadphaseAction::rebuilt);
  ASSERT_EQ(as_vector(bp.pairs()), brute_force(bp.inflated_boxes()));
}

TEST_P(BroadphaseVsBruteForce, AllMethodsAgreeStepByStep) {
  const SceneParam p = GetParam();
  test::SphereSet s = test::random_spheres(p.n, p.size_ratio, p.solid_fraction, 31);
  const double skin = 0.05 * s.min_radius;
  Broadphase embree(settings_for(BroadphaseMethod::embree_bvh, skin));
  Broadphase sweep(settings_for(BroadphaseMethod::sort_and_sweep, skin));
  Broadphase brute(settings_for(BroadphaseMethod::brute_force, skin));
  Random rng(32);
  int refreshes = 0;
  for (int step = 0; step < 12; ++step) {
    const BroadphaseAction a = brute.update(s.bounds());
    ASSERT_EQ(embree.update(s.bounds()), a);
    ASSERT_EQ(sweep.update(s.bounds()), a);
    refreshes += a != BroadphaseAction::skipped;
    ASSERT_TRUE(canonical(brute.pairs()));
    ASSERT_EQ(as_vector(embree.pairs()), as_vector(brute.pairs())) << "step " << step;
    ASSERT_EQ(as_vector(sweep.pairs()), as_vector(brute.pairs())) << "step " << step;
    test::jiggle(s, 0.02 * s.min_radius, rng);
  }
  EXPECT_GT(refreshes, 1);  // the motion did make the lists refresh
}

INSTANTIATE_TEST_SUITE_P(Polydisperse, BroadphaseVsBruteForce,
                         ::testing::Values(SceneParam{6.0, 0.1, 2500}, SceneParam{6.0, 0.6, 2500},
                                           SceneParam{100.0, 0.1, 2500}, SceneParam{100.0, 0.6, 2500}));

TEST(Broadphase, BoxInputWithAnisotropicBoxes) {
  // Per-body world boxes (as from rotated polyhedra), not spheres.
  Random rng(41);
  const std::size_t n = 1500;
  std::vector<Vec3> lo(n), hi(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 c(rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 0.3));
    const Vec3 h(rng.uniform(0.002, 0.03), rng.uniform(0.002, 0.03), rng.uniform(0.001, 0.01));
    lo[i] = c - h;
    hi[i] = c + h;
  }
  Broadphase bp(settings_for(BroadphaseMethod::embree_bvh, 0.001));
  bp.update(BodyBounds::boxes(lo, hi));
  EXPECT_EQ(as_vector(bp.pairs()), brute_force(bp.inflated_boxes()));
  EXPECT_TRUE(is_subset(tight_overlaps(BodyBounds::boxes(lo, hi)), bp.pairs()));
}

TEST(Broadphase, VerletPropertyWithoutUpdate) {
  // Bodies that moved less than half the skin (and, with this containment
  // rule, less than the full skin) need no update: the old list still holds
  // every truly overlapping pair.
  for (const double fraction : {0.499, 0.99}) {
    test::SphereSet s = test::random_spheres(2000, 6.0, 0.5, 51);
    const double skin = 0.1 * s.min_radius;
    Broadphase bp(settings_for(BroadphaseMethod::embree_bvh, skin));
    bp.update(s.bounds());
    const std::vector<BodyPair> listed = as_vector(bp.pairs());
    const std::vector<BodyPair> before = tight_overlaps(s.bounds());

    Random rng(52);
    for (Vec3& c : s.centres)
      c += fraction * skin *
           Vec3(rng.uniform() < 0.5 ? -1 : 1, rng.uniform() < 0.5 ? -1 : 1, rng.uniform() < 0.5 ? -1 : 1);
    const std::vector<BodyPair> after = tight_overlaps(s.bounds());
    std::size_t new_contacts = 0;
    for (const BodyPair& q : after) new_contacts += !std::binary_search(before.begin(), before.end(), q);
    EXPECT_GT(new_contacts, 0u) << "the motion must create contacts for this test to bite";
    EXPECT_TRUE(is_subset(after, listed)) << "fraction " << fraction;

    // The update agrees: nobody left its inflated box, nothing to do.
    EXPECT_EQ(bp.update(s.bounds()), BroadphaseAction::skipped);
    EXPECT_EQ(bp.escaped_bodies(), 0u);
    EXPECT_EQ(as_vector(bp.pairs()), listed);
  }
}

TEST(Broadphase, EscapedBodyTriggersRefitAndIsFound) {
  test::SphereSet s = test::random_spheres(1000, 6.0, 0.3, 61);
  const double skin = 0.1 * s.min_radius;
  Broadphase bp(settings_for(BroadphaseMethod::embree_bvh, skin));
  bp.update(s.bounds());
  // Body 0 moves onto body 1 (more than the skin): a new true contact.
  s.centres[0] = s.centres[1];
  const BodyPair p01{0, 1};
  EXPECT_EQ(bp.update(s.bounds()), BroadphaseAction::refit);
  EXPECT_EQ(bp.escaped_bodies(), 1u);
  EXPECT_TRUE(std::binary_search(bp.pairs().begin(), bp.pairs().end(), p01));
  EXPECT_EQ(as_vector(bp.pairs()), brute_force(bp.inflated_boxes()));
}

TEST(Broadphase, RebuildPolicy) {
  test::SphereSet s = test::random_spheres(500, 6.0, 0.3, 71);
  BroadphaseSettings cfg = settings_for(BroadphaseMethod::embree_bvh, 0.05 * s.min_radius);
  cfg.max_refits = 2;
  Broadphase bp(cfg);
  Random rng(72);
  EXPECT_EQ(bp.update(s.bounds()), BroadphaseAction::rebuilt);
  EXPECT_EQ(bp.update(s.bounds()), BroadphaseAction::skipped);
  const double step = 0.2 * s.min_radius;  // beyond the skin, well below the drift limit
  test::jiggle(s, step, rng);
  EXPECT_EQ(bp.update(s.bounds()), BroadphaseAction::refit);
  test::jiggle(s, step, rng);
  EXPECT_EQ(bp.update(s.bounds()), BroadphaseAction::refit);
  test::jiggle(s, step, rng);
  EXPECT_EQ(bp.update(s.bounds()), BroadphaseAction::rebuilt);  // after max_refits
  // Drift: everything moves by a body size at once.
  for (Vec3& c : s.centres) c += Vec3::Constant(10.0 * s.min_radius);
  EXPECT_EQ(bp.update(s.bounds()), BroadphaseAction::rebuilt);
  // Body count change.
  s.centres.pop_back();
  s.radii.pop_back();
  EXPECT_EQ(bp.update(s.bounds()), BroadphaseAction::rebuilt);
  EXPECT_EQ(as_vector(bp.pairs()), brute_force(bp.inflated_boxes()));
  EXPECT_EQ(bp.stats().updates, 7u);
  EXPECT_EQ(bp.stats().skips, 1u);
  EXPECT_EQ(bp.stats().refits, 2u);
  EXPECT_EQ(bp.stats().rebuilds, 4u);
}

TEST(Broadphase, DeterministicAcrossThreadCounts) {
  test::SphereSet s = test::random_spheres(3000, 100.0, 0.6, 81);
  std::vector<BodyPair> reference;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    Broadphase bp(settings_for(BroadphaseMethod::embree_bvh, 0.1 * s.min_radius));
    bp.update(s.bounds());
    reference = as_vector(bp.pairs());
  }
  ASSERT_TRUE(canonical(reference));
  for (int repeat = 0; repeat < 3; ++repeat) {
    Broadphase bp(settings_for(BroadphaseMethod::embree_bvh, 0.1 * s.min_radius));
    bp.update(s.bounds());
    EXPECT_EQ(as_vector(bp.pairs()), reference);
    bp.invalidate();
    bp.update(s.bounds());
    EXPECT_EQ(as_vector(bp.pairs()), reference);
  }
}

TEST(Broadphase, EmptyAndSingleBody) {
  for (BroadphaseMethod m : {BroadphaseMethod::embree_bvh, BroadphaseMethod::sort_and_sweep,
                             BroadphaseMethod::brute_force}) {
    Broadphase bp(settings_for(m, 0.1));
    std::vector<Vec3> c;
    std::vector<double> r;
    EXPECT_EQ(bp.update(BodyBounds::spheres(c, r)), BroadphaseAction::rebuilt);
    EXPECT_TRUE(bp.pairs().empty());
    c.push_back(Vec3::Zero());
    r.push_back(1.0);
    EXPECT_EQ(bp.update(BodyBounds::spheres(c, r)), BroadphaseAction::rebuilt);
    EXPECT_TRUE(bp.pairs().empty());
    c.push_back(Vec3(2.1, 0, 0));  // gap 0.1 <= 2 * skin: listed
    r.push_back(1.0);
    bp.update(BodyBounds::spheres(c, r));
    ASSERT_EQ(bp.pairs().size(), 1u);
    EXPECT_EQ(bp.pairs()[0], (BodyPair{0, 1}));
  }
}

TEST(Broadphase, RejectsBadInput) {
  EXPECT_THROW(Broadphase(settings_for(BroadphaseMethod::embree_bvh, -1.0)), std::invalid_argument);
  std::vector<Vec3> c{Vec3::Zero(), Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0)};
  std::vector<double> r{1.0, 1.0};
  EXPECT_THROW(BodyBounds::spheres(c, std::span(r).first(1)), std::invalid_argument);
  Broadphase bp(settings_for(BroadphaseMethod::embree_bvh, 0.0));
  EXPECT_THROW(bp.update(BodyBounds::spheres(c, r)), std::invalid_argument);
  c[1] = Vec3(1.5, 0, 0);  // after a failed update the next one rebuilds and works
  EXPECT_EQ(bp.update(BodyBounds::spheres(c, r)), BroadphaseAction::rebuilt);
  EXPECT_EQ(bp.pairs().size(), 1u);
}

TEST(Broadphase, EmbreeDeviceErrorIsReported) {
  BroadphaseSettings cfg = settings_for(BroadphaseMethod::embree_bvh, 0.0);
  cfg.embree_config = "threads=abc";  // Embree refuses to create this device
  try {
    Broadphase bp(cfg);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("rtcNewDevice"), std::string::npos) << e.what();
  }
  // The other methods need no device.
  cfg.method = BroadphaseMethod::sort_and_sweep;
  EXPECT_NO_THROW(Broadphase{cfg});
}
