// Broadphase cost per update (boxes + BVH + pair query) for Embree BVH,
// sort-and-sweep and brute force, and the Verlet skin's effect under motion.
//   build-broad/bin/bench_broadphase
//   build-broad/bin/bench_broadphase --benchmark_filter=Step   (skin table only)
//
// Scene: N spheres, radii log-uniform over 1:6, centres uniform in a cube
// whose side makes the nominal solid fraction 0.6 (balls may overlap, so this
// is a box density like a dense packing's, not a packing).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "polydem/contact/broadphase.hpp"
#include "polydem/contact/sort_and_sweep.hpp"
#include "polydem/util/random.hpp"

using namespace polydem;

namespace {

struct Bodies {
  std::vector<Vec3> centres;
  std::vector<double> radii;
  double mean_radius = 0.0;
  BodyBounds bounds() const { return BodyBounds::spheres(centres, radii); }
};

Bodies make_bodies(std::size_t n, std::uint64_t seed = 1) {
  Random rng(seed);
  Bodies b;
  const double r = 0.001, ratio = 6.0, solid_fraction = 0.6;
  double volume = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ri = r * std::exp(rng.uniform() * std::log(ratio));
    b.radii.push_back(ri);
    b.mean_radius += ri / static_cast<double>(n);
    volume += 4.0 / 3.0 * std::numbers::pi * ri * ri * ri;
  }
  const double side = std::cbrt(volume / solid_fraction);
  for (std::size_t i = 0; i < n; ++i)
    b.centres.push_back(Vec3(rng.uniform(0, side), rng.uniform(0, side), rng.uniform(0, side)));
  return b;
}

// Pairs whose tight boxes (skin 0) overlap: the true candidates.
double tight_pairs(const Bodies& b) {
  std::vector<FloatBox> boxes;
  Vec3 lo, hi;
  for (std::size_t i = 0; i < b.centres.size(); ++i) {
    b.bounds().get(i, lo, hi);
    boxes.push_back(inflate_to_float(lo, hi, 0.0));
  }
  SortAndSweep sweep;
  std::vector<BodyPair> pairs;
  sweep.find_pairs(boxes, pairs);
  return static_cast<double>(pairs.size());
}

BroadphaseSettings settings(BroadphaseMethod m, double skin) {
  BroadphaseSettings s;
  s.method = m;
  s.skin = skin;
  return s;
}

// Full rebuild + pair query every iteration.
void rebuild(benchmark::State& state, BroadphaseMethod method) {
  const Bodies b = make_bodies(static_cast<std::size_t>(state.range(0)));
  Broadphase bp(settings(method, 0.0));
  for (auto _ : state) {
    bp.invalidate();
    bp.update(b.bounds());
    benchmark::DoNotOptimize(bp.pairs().data());
  }
  state.counters["pairs_per_body"] = static_cast<double>(bp.pairs().size()) / static_cast<double>(b.radii.size());
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

// Refit + pair query every iteration: alternate between two configurations
// that differ by 0.01 mean radius, with skin 0 so every update must refresh.
void refit(benchmark::State& state, BroadphaseMethod method) {
  Bodies a = make_bodies(static_cast<std::size_t>(state.range(0)));
  Bodies c = a;
  for (Vec3& x : c.centres) x += Vec3::Constant(0.01 * a.mean_radius);
  BroadphaseSettings s = settings(method, 0.0);
  s.max_refits = 1 << 30;
  Broadphase bp(s);
  bp.update(a.bounds());
  bool flip = false;
  for (auto _ : state) {
    flip = !flip;
    if (bp.update(flip ? c.bounds() : a.bounds()) != BroadphaseAction::refit) state.SkipWithError("no refit");
    benchmark::DoNotOptimize(bp.pairs().data());
  }
  state.counters["pairs_per_body"] = static_cast<double>(bp.pairs().size()) / static_cast<double>(a.radii.size());
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_Rebuild_Embree(benchmark::State& s) { rebuild(s, BroadphaseMethod::embree_bvh); }
void BM_Rebuild_SortAndSweep(benchmark::State& s) { rebuild(s, BroadphaseMethod::sort_and_sweep); }
void BM_Rebuild_BruteForce(benchmark::State& s) { rebuild(s, BroadphaseMethod::brute_force); }
void BM_Refit_Embree(benchmark::State& s) { refit(s, BroadphaseMethod::embree_bvh); }
void BM_Refit_SortAndSweep(benchmark::State& s) { refit(s, BroadphaseMethod::sort_and_sweep); }

BENCHMARK(BM_Rebuild_Embree)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Refit_Embree)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Rebuild_SortAndSweep)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Refit_SortAndSweep)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Rebuild_BruteForce)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Rebuild_BruteForce)->Arg(100000)->Iterations(1)->Unit(benchmark::kMillisecond);

// A DEM-like step loop: every body random-walks by up to 0.005 mean radius
// per axis per step (motion not timed); update() as the step would call it.
// Arguments: N, skin in thousandths of the mean radius, method.
void BM_Step(benchmark::State& state) {
  Bodies b = make_bodies(static_cast<std::size_t>(state.range(0)));
  const double skin = 1e-3 * static_cast<double>(state.range(1)) * b.mean_radius;
  const auto method = static_cast<BroadphaseMethod>(state.range(2));
  Broadphase bp(settings(method, skin));
  bp.update(b.bounds());
  const BroadphaseStats before = bp.stats();
  Random rng(99);
  const double step = 0.005 * b.mean_radius;
  double pairs = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    for (Vec3& c : b.centres) c += Vec3(rng.uniform(-step, step), rng.uniform(-step, step), rng.uniform(-step, step));
    state.ResumeTiming();
    bp.update(b.bounds());
    pairs += static_cast<double>(bp.pairs().size());
  }
  const BroadphaseStats& st = bp.stats();
  const double updates = static_cast<double>(st.updates - before.updates);
  const double refreshes = static_cast<double>(st.refits + st.rebuilds - before.refits - before.rebuilds);
  const double n = static_cast<double>(b.radii.size());
  state.counters["pairs_per_body"] = pairs / updates / n;
  state.counters["tight_pairs_per_body"] = tight_pairs(b) / n;
  state.counters["refresh_fraction"] = refreshes / updates;
  state.counters["rebuilds"] = static_cast<double>(st.rebuilds - before.rebuilds);
  state.SetLabel(method == BroadphaseMethod::embree_bvh ? "embree" : "sort_and_sweep");
}

void step_args(benchmark::internal::Benchmark* bm) {
  // Sort-and-sweep at 100k costs about a second per refresh (BM_Rebuild_*),
  // too slow for 300 steps; it runs up to 10k here.
  for (int method : {0, 1})
    for (long n : {1000, 10000, 100000})
      for (long skin : {0, 50, 200})
        if (method == 0 || n <= 10000) bm->Args({n, skin, method});
}
BENCHMARK(BM_Step)->Apply(step_args)->Iterations(300)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
