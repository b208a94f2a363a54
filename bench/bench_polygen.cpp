// polygen generation cost. The headline case is the Table 1 sample at 10-60 mm
// for a 300 x 300 x 200 mm box at e = 0.35 (a few thousand particles):
//   build-polygen/bin/bench_polygen --benchmark_filter=Table1
// Per-particle pieces (build, descriptors, clump fit) and library I/O are
// timed separately.
#include <benchmark/benchmark.h>

#include <sstream>

#include "polydem/geometry/cut_particle.hpp"
#include "polydem/geometry/descriptors.hpp"
#include "polydem/gradation/clump_fit.hpp"
#include "polydem/gradation/generator.hpp"
#include "polydem/io/library.hpp"

using namespace polydem;

namespace {

GenerateSettings table1_box(SizeBy by, int level) {
  GenerateSettings s;
  s.curve = table1_gradation();
  s.gradation = model_gradation(s.curve, 0.010, FineTreatment::scalp);
  s.amount = amount_from_box(Vec3(0.3, 0.3, 0.2), porosity_from_void_ratio(0.35), 2650);
  s.particle.sphere = {SphereTessellation::icosphere, level, SphereFit::inscribed};
  s.size_by = by;
  return s;
}

void report(benchmark::State& state, const GeneratedLibrary& g) {
  state.counters["library_particles"] = static_cast<double>(g.library.particles.size());
  state.counters["built"] = static_cast<double>(g.report.particles_built);
  state.counters["built_per_s"] =
      benchmark::Counter(static_cast<double>(g.report.particles_built), benchmark::Counter::kIsRate);
}

void BM_Table1Box(benchmark::State& state) {
  const SizeBy by = state.range(0) == 0 ? SizeBy::sieve : SizeBy::sphere;
  const GenerateSettings s = table1_box(by, static_cast<int>(state.range(1)));
  for (auto _ : state) {
    GeneratedLibrary g = generate_library(s);
    benchmark::DoNotOptimize(g.library.particles.data());
    report(state, g);
  }
}
BENCHMARK(BM_Table1Box)
    ->ArgNames({"sphere_size", "level"})
    ->Args({0, 2})
    ->Args({1, 2})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

const ParticleLibrary& sample_library() {
  static const ParticleLibrary lib = [] {
    GenerateSettings s = table1_box(SizeBy::sieve, 1);
    s.amount = amount_from_mass(3.0, 2650);
    return generate_library(s).library;
  }();
  return lib;
}

void BM_WriteLibrary(benchmark::State& state) {
  const ParticleLibrary& lib = sample_library();
  std::size_t bytes = 0;
  for (auto _ : state) {
    std::ostringstream os;
    write_library(lib, os);
    bytes = os.str().size();
  }
  state.counters["particles"] = static_cast<double>(lib.particles.size());
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes * state.iterations()));
}
BENCHMARK(BM_WriteLibrary)->Unit(benchmark::kMillisecond);

void BM_ReadLibrary(benchmark::State& state) {
  const ParticleLibrary& lib = sample_library();
  std::ostringstream os;
  write_library(lib, os);
  const std::string text = os.str();
  for (auto _ : state) {
    std::istringstream in(text);
    benchmark::DoNotOptimize(read_library(in, "bench").particles.size());
  }
  state.counters["particles"] = static_cast<double>(lib.particles.size());
  state.SetBytesProcessed(static_cast<std::int64_t>(text.size() * state.iterations()));
}
BENCHMARK(BM_ReadLibrary)->Unit(benchmark::kMillisecond);

void BM_BuildParticle(benchmark::State& state) {
  ParticleSpec spec;
  spec.sphere.resolution = static_cast<int>(state.range(0));
  const ParticleFactory f(spec);
  std::uint64_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(f.make(1.0, stream_seed(1, i++)).props.volume);
}
BENCHMARK(BM_BuildParticle)->ArgName("level")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_Describe(benchmark::State& state) {
  ParticleSpec spec;
  spec.sphere.resolution = static_cast<int>(state.range(0));
  const CutParticle p = ParticleFactory(spec).make(1.0, 7);
  for (auto _ : state) benchmark::DoNotOptimize(describe(p.shape, p.props.volume).sieve_size);
}
BENCHMARK(BM_Describe)->ArgName("level")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_ClumpFit(benchmark::State& state) {
  const CutParticle p = ParticleFactory(ParticleSpec{}).make(1.0, 7);
  for (auto _ : state) benchmark::DoNotOptimize(fit_clump(p.shape, static_cast<int>(state.range(0))).coverage);
}
BENCHMARK(BM_ClumpFit)->ArgName("spheres")->Arg(8)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
