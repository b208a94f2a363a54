// Building blocks of the broadphase: float rounding of boxes, the canonical
// pair list, and sort-and-sweep against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <set>

#include "broadphase_scenes.hpp"
#include "polydem/contact/aabb.hpp"
#include "polydem/contact/brute_force_pairs.hpp"
#include "polydem/contact/pair_list.hpp"
#include "polydem/contact/sort_and_sweep.hpp"

using namespace polydem;

namespace {

std::vector<FloatBox> inflated(const test::SphereSet& s, double skin) {
  std::vector<FloatBox> boxes;
  Vec3 lo, hi;
  const BodyBounds b = s.bounds();
  for (std::size_t i = 0; i < b.size(); ++i) {
    b.get(i, lo, hi);
    boxes.push_back(inflate_to_float(lo, hi, skin));
  }
  return boxes;
}

}  // namespace

TEST(BroadphaseBoxes, RoundingIsTightAndOutward) {
  Random rng(7);
  const float inf = std::numeric_limits<float>::infinity();
  for (int t = 0; t < 100000; ++t) {
    const double x = rng.uniform(-1.0, 1.0) * std::pow(10.0, rng.uniform(-8.0, 8.0));
    const float lo = round_down_to_float(x);
    const float hi = round_up_to_float(x);
    ASSERT_LE(static_cast<double>(lo), x);
    ASSERT_GT(static_cast<double>(std::nextafter(lo, inf)), x);  // largest float <= x
    ASSERT_GE(static_cast<double>(hi), x);
    ASSERT_LT(static_cast<double>(std::nextafter(hi, -inf)), x);  // smallest float >= x
  }
  // Exactly representable values stay put.
  EXPECT_EQ(round_down_to_float(0.5), 0.5f);
  EXPECT_EQ(round_up_to_float(-3.0), -3.0f);
}

TEST(BroadphaseBoxes, InflatedBoxContainsTightBox) {
  Random rng(8);
  for (int t = 0; t < 10000; ++t) {
    const Vec3 c(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10));
    const double r = rng.uniform(1e-4, 1.0);
    const double skin = t % 3 == 0 ? 0.0 : rng.uniform(0.0, 0.1);
    const Vec3 lo = c - Vec3::Constant(r), hi = c + Vec3::Constant(r);
    const FloatBox b = inflate_to_float(lo, hi, skin);
    ASSERT_TRUE(contains(b, lo, hi));
    ASSERT_TRUE(contains(b, lo - Vec3::Constant(skin * 0.999), hi + Vec3::Constant(skin * 0.999)));
    // Moving the tight box by more than skin + float slack leaves the inflated box.
    const Vec3 shift(skin + 1e-5 * (std::abs(c.x()) + r + 1.0), 0, 0);
    ASSERT_FALSE(contains(b, lo + shift, hi + shift));
  }
}

TEST(BroadphaseBoxes, TouchingBoxesOverlap) {
  const FloatBox a{{0, 0, 0}, {1, 1, 1}};
  const FloatBox b{{1, 0, 0}, {2, 1, 1}};                  // shares a face
  const FloatBox c{{std::nextafter(1.0f, 2.0f), 0, 0}, {2, 1, 1}};  // one ulp apart
  EXPECT_TRUE(overlaps(a, b));
  EXPECT_TRUE(overlaps(b, a));
  EXPECT_FALSE(overlaps(a, c));
  EXPECT_FALSE(overlaps(c, a));
}

TEST(BroadphasePairSorter, SortsAndDedupesAcrossChunks) {
  Random rng(3);
  const std::size_t n = 300;
  std::vector<std::vector<std::uint64_t>> buffers(4);
  std::set<std::pair<std::uint32_t, std::uint32_t>> truth;
  for (int t = 0; t < 5000; ++t) {
    const auto a = static_cast<std::uint32_t>(rng.below(n));
    auto b = static_cast<std::uint32_t>(rng.below(n));
    if (a == b) b = (b + 1) % n;
    truth.insert({std::min(a, b), std::max(a, b)});
    buffers[rng.below(4)].push_back(pair_key(a, b));
    if (t % 3 == 0) buffers[rng.below(4)].push_back(pair_key(b, a));  // same pair again, other order
  }
  std::vector<std::span<const std::uint64_t>> chunks(buffers.begin(), buffers.end());
  PairSorter sorter;
  std::vector<BodyPair> out;
  sorter.sort(n, chunks, out);
  ASSERT_EQ(out.size(), truth.size());
  std::size_t k = 0;
  for (const auto& [a, b] : truth) {
    EXPECT_EQ(out[k].first, a);
    EXPECT_EQ(out[k].second, b);
    ++k;
  }
  // Reusing the sorter on other input gives that input's answer.
  const std::vector<std::uint64_t> one{pair_key(5, 2)};
  const std::span<const std::uint64_t> chunk(one);
  sorter.sort(n, std::span(&chunk, 1), out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], (BodyPair{2, 5}));
}

struct SceneParam {
  double size_ratio;
  double solid_fraction;
  std::size_t n;
};

class SortAndSweepVsBruteForce : public ::testing::TestWithParam<SceneParam> {};

TEST_P(SortAndSweepVsBruteForce, SamePairsOverMotion) {
  const SceneParam p = GetParam();
  test::SphereSet s = test::random_spheres(p.n, p.size_ratio, p.solid_fraction, 11);
  Random rng(12);
  SortAndSweep sweep;
  std::vector<BodyPair> expected, got;
  for (int step = 0; step < 4; ++step) {
    const auto boxes = inflated(s, 0.05 * s.min_radius);
    brute_force_pairs(boxes, expected);
    sweep.find_pairs(boxes, got);
    ASSERT_FALSE(expected.empty());
    ASSERT_EQ(got, expected) << "step " << step;
    // Small motions keep the previous order nearly sorted; the last one scrambles it.
    test::jiggle(s, step < 2 ? 0.2 * s.min_radius : 50.0 * s.min_radius, rng);
  }
}

INSTANTIATE_TEST_SUITE_P(Polydisperse, SortAndSweepVsBruteForce,
                         ::testing::Values(SceneParam{6.0, 0.1, 2000}, SceneParam{6.0, 0.6, 2000},
                                           SceneParam{100.0, 0.1, 2000}, SceneParam{100.0, 0.6, 2000}));

TEST(SortAndSweep, GridOfTouchingCubes) {
  // Unit cubes on an integer grid: each touches its 26 neighbours exactly.
  std::vector<FloatBox> boxes;
  const int m = 6;
  for (int x = 0; x < m; ++x)
    for (int y = 0; y < m; ++y)
      for (int z = 0; z < m; ++z)
        boxes.push_back({{float(x), float(y), float(z)}, {float(x + 1), float(y + 1), float(z + 1)}});
  std::vector<BodyPair> expected, got;
  brute_force_pairs(boxes, expected);
  // Pairs of grid cells at Chebyshev distance 1: ((3m-2)^3 - m^3) / 2 ordered-halved.
  const std::size_t cells = static_cast<std::size_t>(m) * m * m;
  const std::size_t neighbours = static_cast<std::size_t>(3 * m - 2) * (3 * m - 2) * (3 * m - 2) - cells;
  EXPECT_EQ(expected.size(), neighbours / 2);
  SortAndSweep sweep;
  sweep.find_pairs(boxes, got);
  EXPECT_EQ(got, expected);
}
