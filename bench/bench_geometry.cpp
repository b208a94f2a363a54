// Cost of building one cut particle with exact mass properties.
//   build/bin/bench_geometry
#include <benchmark/benchmark.h>
#include <tbb/parallel_for.h>

#include "polydem/geometry/cut_particle.hpp"
#include "polydem/geometry/descriptors.hpp"
#include "polydem/util/random.hpp"

using namespace polydem;

namespace {

ParticleSpec spec_for(SphereTessellation t, int res, int grid_bits, bool curved) {
  ParticleSpec s;
  s.sphere = {t, res, SphereFit::inscribed};
  s.grid_bits = grid_bits;
  s.curved_volume = curved;
  return s;
}

void run(benchmark::State& state, const ParticleSpec& spec) {
  const ParticleFactory factory(spec);
  std::uint64_t seed = 0;
  std::size_t verts = 0;
  for (auto _ : state) {
    CutParticle p = factory.make(0.01, seed++);
    verts += p.shape.vertex_count();
    benchmark::DoNotOptimize(p.props.volume);
  }
  state.counters["sphere_vertices"] = sphere_vertex_count(spec.sphere);
  state.counters["shape_vertices"] = static_cast<double>(verts) / state.iterations();
  state.SetItemsProcessed(state.iterations());
}

void BM_CutParticle_Icosphere(benchmark::State& state) {
  run(state, spec_for(SphereTessellation::icosphere, static_cast<int>(state.range(0)), 30, false));
}
BENCHMARK(BM_CutParticle_Icosphere)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMicrosecond);

void BM_CutParticle_Fibonacci(benchmark::State& state) {
  run(state, spec_for(SphereTessellation::fibonacci, static_cast<int>(state.range(0)), 30, false));
}
BENCHMARK(BM_CutParticle_Fibonacci)->Arg(40)->Arg(100)->Arg(200)->Unit(benchmark::kMicrosecond);

void BM_CutParticle_NoSnapping(benchmark::State& state) {
  run(state, spec_for(SphereTessellation::fibonacci, static_cast<int>(state.range(0)), 0, false));
}
BENCHMARK(BM_CutParticle_NoSnapping)->Arg(40)->Arg(200)->Unit(benchmark::kMicrosecond);

void BM_CutParticle_WithCurvedVolume(benchmark::State& state) {
  run(state, spec_for(SphereTessellation::icosphere, 2, 30, true));
}
BENCHMARK(BM_CutParticle_WithCurvedVolume)->Unit(benchmark::kMicrosecond);

void BM_Descriptors(benchmark::State& state) {
  const ParticleFactory factory(spec_for(SphereTessellation::icosphere, 2, 30, false));
  const CutParticle p = factory.make(0.01, 1);
  for (auto _ : state) benchmark::DoNotOptimize(describe(p.shape, p.props.volume));
}
BENCHMARK(BM_Descriptors)->Unit(benchmark::kMicrosecond);

/// The target: 10,000 particles (162-vertex icosphere, 3 planes) with
/// exact properties, built in parallel on all cores (wall time).
void BM_Library10k(benchmark::State& state) {
  const ParticleFactory factory(spec_for(SphereTessellation::icosphere, 2, 30, false));
  const std::size_t n = 10000;
  std::vector<double> volume(n);
  for (auto _ : state) {
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
      volume[i] = factory.make(0.01, stream_seed(1, i)).props.volume;
    });
    benchmark::DoNotOptimize(volume.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_Library10k)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
