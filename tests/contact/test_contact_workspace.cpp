// ContactWorkspace and ContactCache hygiene: a cache handed to the wrong pair
// is detected and reset, and the hot calls allocate nothing once the
// workspace has grown (counted by replacing the global operator new).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "polydem/contact/convex_contact.hpp"
#include "polydem/contact/manifold.hpp"
#include "polydem/contact/overlap.hpp"
#include "polydem/contact/wall_contact.hpp"
#include "test_narrow_fixtures.hpp"

namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace polydem;
using namespace polydem::testing;

namespace {

// An overlapping pair of fine cut-sphere particles whose cache ends on the
// given feature (after a few cached steps).
bool cache_with_feature(ContactFeature feature, ContactCache& cache, ContactWorkspace& ws) {
  const Library& lib = Library::get();
  Random rng(11);
  for (int i = 0; i < 400; ++i) {
    const ConvexShape& a = lib.fine[rng.below(lib.fine.size())].shape;
    const ConvexShape& b = lib.fine[rng.below(lib.fine.size())].shape;
    Pose pa, pb;
    place(a, b, rng, 1e-3 * (a.bounding_radius + b.bounding_radius), pa, pb);
    cache.reset();
    const ConvexContact c = collide(a, pa, b, pb, cache, ws);
    if (c.status == ContactStatus::penetrating && cache.feature == feature) return true;
  }
  return false;
}

}  // namespace

TEST(ContactCache, ForeignCacheIsDetectedAndReset) {
  ContactWorkspace ws;
  const ConvexShape cube = box_shape({0.004, 0.004, 0.004});
  const ConvexShape slab = box_shape({0.006, 0.005, 0.002});
  Random rng(5);
  for (ContactFeature f : {ContactFeature::edge_edge, ContactFeature::face_a, ContactFeature::face_b}) {
    ContactCache foreign;
    ASSERT_TRUE(cache_with_feature(f, foreign, ws)) << "no pair ended on feature " << int(f);
    // Indices of a 160-vertex particle: out of range for a box.
    std::uint32_t max_index = 0;
    for (int k = 0; k < 4; ++k) max_index = std::max({max_index, foreign.simplex_a[k], foreign.simplex_b[k]});
    for (int k = 0; k < 4; ++k) max_index = std::max(max_index, foreign.feature_index[k]);
    EXPECT_GE(max_index, cube.vertex_count());
    for (int trial = 0; trial < 20; ++trial) {
      Pose pa, pb;
      place(cube, slab, rng, (trial % 2 ? 1e-4 : -1e-4), pa, pb);
      ContactCache cache = foreign;
      EXPECT_FALSE(cache.fits(cube, slab));
      const ConvexContact warm = collide(cube, pa, slab, pb, cache, ws);
      const ConvexContact cold = collide(cube, pa, slab, pb, ws);
      EXPECT_TRUE(cache.fits(cube, slab));
      EXPECT_FALSE(warm.from_cache);
      EXPECT_EQ(warm.status, cold.status);
      EXPECT_NEAR(warm.distance, cold.distance, 1e-15);
      // GJK alone resets it as well.
      ContactCache g = foreign;
      const MinkowskiPair pair(cube, pa, slab, pb);
      const GjkResult r = gjk(pair, {}, &g);
      EXPECT_TRUE(g.fits(cube, slab));
      for (int k = 0; k < g.simplex_count; ++k) EXPECT_LT(g.simplex_a[k], cube.vertex_count());
      EXPECT_EQ(r.status == GjkStatus::overlapping, cold.status != ContactStatus::separated);
    }
  }
}

TEST(ContactWorkspace, HotCallsAllocateNothingAfterWarmUp) {
  const Library& lib = Library::get();
  Random rng(21);
  struct P { const ConvexShape* a; const ConvexShape* b; Pose pa, pb; };
  std::vector<P> pairs;
  for (int i = 0; i < 64; ++i) {
    P p{&lib.fine[rng.below(lib.fine.size())].shape, &lib.coarse[rng.below(lib.coarse.size())].shape, {}, {}};
    place(*p.a, *p.b, rng, 2e-3 * (p.a->bounding_radius + p.b->bounding_radius), p.pa, p.pb);
    pairs.push_back(p);
  }
  std::vector<ContactCache> caches(pairs.size());
  const Plane floor{Vec3::UnitZ(), 0.0};
  ContactWorkspace ws;
  double sink = 0;
  auto sweep = [&] {
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const P& p = pairs[k];
      const ConvexContact c = collide(*p.a, p.pa, *p.b, p.pb, caches[k], ws);
      sink += contact_manifold(*p.a, p.pa, *p.b, p.pb, c, ws).count;
      sink += contact_manifold(*p.a, p.pa, *p.b, p.pb, c, caches[k], ws).count;
      sink += exact_overlap(*p.a, p.pa, *p.b, p.pb, ws).volume;
      sink += wall_contact(*p.a, p.pa, floor, ws).volume;
      sink += collide(*p.a, p.pa, *p.b, p.pb, ws).distance;
    }
  };
  sweep();  // warm-up: the workspace grows to the largest pair
  const long before = g_allocations.load();
  sweep();
  sweep();
  const long after = g_allocations.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
  // The counter does count: a vector that grows allocates.
  std::vector<int>* v = new std::vector<int>(100);
  EXPECT_GT(g_allocations.load(), after);
  delete v;
}
