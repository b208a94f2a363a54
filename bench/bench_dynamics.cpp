// Dynamics benchmark: a settled packing of cut-sphere polyhedra (Table 1
// particle construction: icosphere level 2, three planes, zeta in {0.3, 0.4,
// 0.5}) in a box under gravity, 2 threads, for each contact law, and the same
// packing as spheres. items_per_second = particle-steps/s.
//
// Sizes: sphere radii log-uniform in [5, 10] mm (the 10-20 mm class of Table 1),
// POLYDEM_BENCH_PARTICLES particles (default 3000) on a lattice, settled before
// timing: at 10 g with local damping 0.7 until the contacts per particle stop
// growing, then at g until the unbalanced force ratio is below 2e-2 (caps on
// the simulated time). The polyhedra settle once (manifold law) and every
// polyhedron law starts from that state; the settled states are cached as
// World::save() files in POLYDEM_BENCH_CACHE (default: the temp directory), so
// only the first run pays the setup. Each run prints the profile (broadphase,
// narrowphase + laws, reduction, integration, cache share).
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <span>
#include <vector>

#include "polydem/dynamics/world.hpp"
#include "polydem/geometry/cut_particle.hpp"
#include "polydem/util/random.hpp"

using namespace polydem;

namespace {

int particle_count() {
  const char* e = std::getenv("POLYDEM_BENCH_PARTICLES");
  return e ? std::atoi(e) : 3000;
}

struct Packing {
  std::unique_ptr<World> world;
  double setup_s = 0;
};

World make_packing(bool spheres, ContactLaw law, int n) {
  WorldSettings s;
  s.laws.law = law;
  s.laws.material = ContactMaterial{};  // paper: kn 1e6, kn/ks 2.5, mu 0.4, 2650
  s.laws.restitution = 0.5;
  s.laws.local_damping = 0.7;
  s.gravity = Vec3(0, 0, -9.81);
  s.threads = 2;
  World w(s);
  ParticleSpec spec;
  ParticleFactory factory(spec);
  Random rng(42);
  const int distinct = spheres ? 0 : std::min(n, 300);
  std::vector<std::uint32_t> ids;
  for (int i = 0; i < distinct; ++i) {
    const double r = 0.005 * std::exp(std::log(2.0) * rng.uniform());
    CutParticle p = factory.make(r, 1000 + i);
    ids.push_back(w.add_shape(p.shape));
  }
  const double rmax = 0.01, pitch = 2.0 * rmax + 2e-4;
  const int side = static_cast<int>(std::ceil(std::sqrt(n / 6.0)));  // tall box, 6+ layers
  // Each particle is jittered inside its lattice cell by as much as its size
  // allows (no initial overlaps): on an exact lattice they would fall in
  // columns and settle as stacks (under 2 contacts per particle).
  for (int i = 0; i < n; ++i) {
    const int ix = i % side, iy = (i / side) % side, iz = i / (side * side);
    const double r = spheres ? 0.005 * std::exp(std::log(2.0) * rng.uniform()) : w.shape(ids[i % distinct]).bounding_radius;
    const double a = std::max(0.0, 0.5 * pitch - r - 1e-4);
    const Vec3 x(pitch * ix + a * (2 * rng.uniform() - 1), pitch * iy + a * (2 * rng.uniform() - 1),
                 rmax + pitch * iz + a * (2 * rng.uniform() - 1));
    if (spheres) {
      w.add_sphere(r, World::sphere_mass(r, 2650), x);
    } else {
      const Quat4 q{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
      const auto id = ids[i % distinct];
      w.add_polyhedron(id, w.polyhedron_mass(id, 2650), x, q);
    }
  }
  const double lo = -rmax * 1.05, hi = pitch * (side - 1) + rmax * 1.05;
  w.add_wall(Wall::plane(Vec3::Zero(), Vec3::UnitZ(), 0.4));
  w.add_wall(Wall::plane(Vec3(lo, 0, 0), Vec3::UnitX()));
  w.add_wall(Wall::plane(Vec3(hi, 0, 0), -Vec3::UnitX()));
  w.add_wall(Wall::plane(Vec3(0, lo, 0), Vec3::UnitY()));
  w.add_wall(Wall::plane(Vec3(0, hi, 0), -Vec3::UnitY()));
  return w;
}

std::filesystem::path cache_file(bool spheres, int n) {
  const char* e = std::getenv("POLYDEM_BENCH_CACHE");
  const std::filesystem::path dir = e ? std::filesystem::path(e) : std::filesystem::temp_directory_path();
  return dir / ("polydem_bench_settled_" + std::string(spheres ? "sphere" : "polyhedron") + "_" + std::to_string(n) +
                "_v4.world");
}

bool load_cached(World& w, const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  if (!in) return false;
  std::vector<char> raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    w.restore(std::span<const std::byte>(reinterpret_cast<const std::byte*>(raw.data()), raw.size()));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "settled cache %s not usable (%s): settling again\n", f.c_str(), e.what());
    return false;
  }
  return true;
}

void settle(World& w) {
  // Settling runs at safety 0.25 (damped motion), 30 g then g, local damping 0.7.
  WorldSettings s = w.settings();
  const WorldSettings s0 = s;
  s.safety = 0.25;
  s.gravity *= 30;
  s.laws.local_damping = 0.7;
  w.set_settings(s);
  const auto chunk = static_cast<std::int64_t>(0.005 / w.time_step().used);
  double last = -1;
  int flat = 0;
  for (int k = 0; k < 30; ++k) {  // <= 0.15 s at 30 g
    w.step(chunk);
    const double z = w.coordination_number(), u = w.unbalanced_force_ratio();
    std::fprintf(stderr, "settle 30 g: t %.3f s, contacts/particle %.2f, unbalanced %.3g\n", w.time(), z, u);
    flat = z < last * 1.01 ? flat + 1 : 0;
    if (flat >= 2 && u < 0.05) break;
    last = z;
  }
  s.gravity = s0.gravity;
  w.set_settings(s);
  for (int k = 0; k < 12; ++k) {  // <= 0.06 s at g
    w.step(chunk);
    const double u = w.unbalanced_force_ratio();
    std::fprintf(stderr, "settle g: t %.3f s, contacts/particle %.2f, unbalanced %.3g\n", w.time(),
                 w.coordination_number(), u);
    if (k >= 1 && u < 2e-2) break;
  }
  s.safety = s0.safety;
  s.laws.local_damping = 0.1;  // what a quasi-static stage runs with
  w.set_settings(s);
}

/// The settled packing of `spheres` (polyhedra: settled with the manifold law).
const World& settled(bool spheres) {
  static std::map<bool, std::unique_ptr<World>> cache;
  auto it = cache.find(spheres);
  if (it != cache.end()) return *it->second;
  const int n = particle_count();
  auto w = std::make_unique<World>();
  const auto f = cache_file(spheres, n);
  if (!load_cached(*w, f)) {
    *w = make_packing(spheres, ContactLaw::manifold, n);
    settle(*w);
    const auto bytes = w->save();
    std::ofstream out(f, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out) std::fprintf(stderr, "could not write the settled cache %s\n", f.c_str());
  }
  return *cache.emplace(spheres, std::move(w)).first->second;
}

Packing& packing(bool spheres, ContactLaw law) {
  static std::map<int, Packing> cache;
  const int key = spheres ? 99 : static_cast<int>(law);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const auto t0 = std::chrono::steady_clock::now();
  Packing p;
  p.world = std::make_unique<World>(settled(spheres));
  WorldSettings s = p.world->settings();
  s.laws.law = law;
  p.world->set_settings(s);
  p.setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return cache.emplace(key, std::move(p)).first->second;
}

/// The held-manifold variant's ManifoldSettings::hold_fraction
/// (POLYDEM_BENCH_PERSIST; default the scenes' default).
double bench_persist() {
  const char* e = std::getenv("POLYDEM_BENCH_PERSIST");
  return e ? std::atof(e) : 0.1;
}

void run(benchmark::State& state, bool spheres, ContactLaw law, int threads = 2, double persist = 0) {
  Packing* pk = nullptr;
  try {
    pk = &packing(spheres, law);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  World& w = *pk->world;
  // POLYDEM_BENCH_SPHERE_ORIENTATION=1: spheres turn too (WorldSettings::sphere_orientation)
  const char* so = std::getenv("POLYDEM_BENCH_SPHERE_ORIENTATION");
  const bool orient = so && std::atoi(so) != 0;
  if (w.settings().threads != threads || w.settings().manifold.hold_fraction != persist ||
      w.settings().sphere_orientation != orient) {
    WorldSettings s = w.settings();
    s.threads = threads;
    s.manifold.hold_fraction = persist;
    s.sphere_orientation = orient;
    w.set_settings(s);
  }
  w.reset_profile();
  try {
    w.step(1);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  w.reset_profile();
  timespec c0{}, c1{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
  for (auto _ : state) w.step(20);
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
  const double cpu_s = (c1.tv_sec - c0.tv_sec) + 1e-9 * (c1.tv_nsec - c0.tv_nsec);
  const auto& p = w.profile();
  const double n = static_cast<double>(w.body_count());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 20 * static_cast<std::int64_t>(n));
  state.counters["particles"] = n;
  // load-independent figure: particle-steps per second of process CPU time
  // (all threads); times the thread count it is what an idle machine would give
  // with perfect scaling
  state.counters["per_cpu_s"] = cpu_s > 0 ? static_cast<double>(state.iterations()) * 20 * n / cpu_s : 0;
  state.counters["threads"] = w.settings().threads;
  state.counters["contacts_per_particle"] = w.coordination_number();
  state.counters["bytes_per_particle"] = static_cast<double>(w.memory_bytes()) / n;
  state.counters["unbalanced"] = w.unbalanced_force_ratio();
  state.counters["dt_us"] = w.time_step().used * 1e6;
  state.counters["setup_s"] = pk->setup_s;
  const double tot = p.total > 0 ? p.total : 1;
  std::printf(
      "profile %-22s steps %llu: broadphase %.1f%%, narrowphase+manifold+laws %.1f%%, reduction+damping %.1f%%, "
      "integration %.1f%%; warm-cache share %.1f%% of %llu pair queries; %llu held manifolds; list rebuilds %llu\n",
      spheres ? "sphere" : to_string(law).c_str(), static_cast<unsigned long long>(p.steps), 100 * p.broadphase / tot,
      100 * p.narrowphase / tot, 100 * p.laws / tot, 100 * p.integration / tot,
      p.pair_queries ? 100.0 * p.cache_hits / p.pair_queries : 0.0, static_cast<unsigned long long>(p.pair_queries),
      static_cast<unsigned long long>(p.held), static_cast<unsigned long long>(p.list_rebuilds));
}

/// POLYDEM_BENCH_ITERATIONS=N: every benchmark runs exactly N iterations of
/// 20 steps from the settled packing, so that two builds compared in one run
/// step through the same states (with a minimum time instead, the faster
/// build runs more steps of a packing that still moves, and its contacts per
/// particle differ).
void fixed_iterations(benchmark::internal::Benchmark* b) {
  const char* e = std::getenv("POLYDEM_BENCH_ITERATIONS");
  if (e && std::atol(e) > 0) b->Iterations(std::atol(e));
}

}  // namespace

static void BM_SettledPacking_point(benchmark::State& s) { run(s, false, ContactLaw::point); }
static void BM_SettledPacking_manifold(benchmark::State& s) { run(s, false, ContactLaw::manifold); }
static void BM_SettledPacking_held(benchmark::State& s) { run(s, false, ContactLaw::manifold, 2, bench_persist()); }
static void BM_SettledPacking_volume(benchmark::State& s) { run(s, false, ContactLaw::volume); }
static void BM_SettledPacking_sphere(benchmark::State& s) { run(s, true, ContactLaw::point); }
// one thread: the per-core figure to set beside LIGGGHTS' (one core)
static void BM_SettledPacking_sphere1(benchmark::State& s) { run(s, true, ContactLaw::point, 1); }
BENCHMARK(BM_SettledPacking_point)->Name("BM_SettledPacking/polyhedron_point")->Unit(benchmark::kMillisecond)->UseRealTime()->Apply(fixed_iterations);
BENCHMARK(BM_SettledPacking_manifold)->Name("BM_SettledPacking/polyhedron_manifold")->Unit(benchmark::kMillisecond)->UseRealTime()->Apply(fixed_iterations);
BENCHMARK(BM_SettledPacking_held)->Name("BM_SettledPacking/polyhedron_manifold_held")->Unit(benchmark::kMillisecond)->UseRealTime()->Apply(fixed_iterations);
BENCHMARK(BM_SettledPacking_volume)->Name("BM_SettledPacking/polyhedron_volume")->Unit(benchmark::kMillisecond)->UseRealTime()->Apply(fixed_iterations);
BENCHMARK(BM_SettledPacking_sphere)->Name("BM_SettledPacking/sphere")->Unit(benchmark::kMillisecond)->UseRealTime()->Apply(fixed_iterations);
BENCHMARK(BM_SettledPacking_sphere1)->Name("BM_SettledPacking/sphere_1thread")->Unit(benchmark::kMillisecond)->UseRealTime()->Apply(fixed_iterations);

BENCHMARK_MAIN();
