// The direct shear pipeline on a tiny sample: every stage runs for every
// representation, and its figures are checked against independent
// measurements (the plane's contacts against the box's walls, the servo
// against its target, the force balance against the contacts).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numeric>

#include "polydem/gradation/generator.hpp"
#include "polydem/io/library.hpp"
#include "polydem/scenes/shear_run.hpp"
#include "polydem/scenes/shear_study.hpp"
#include "../sanitized.hpp"
#include "shear_fixtures.hpp"

using namespace polydem;
namespace fs = std::filesystem;

namespace {

using test::tiny_library;
using test::tiny_spec;

std::string temp_dir(const std::string& tag) { return test::temp_path("shear_" + tag); }

std::string library_file(Representation rep) {
  static std::map<Representation, std::string> made;
  auto it = made.find(rep);
  if (it != made.end()) return it->second;
  const std::string path = temp_dir("lib_" + to_string(rep)) + ".polylib";
  write_library_file(tiny_library(rep), path);
  return made[rep] = path;
}

/// 10-15 mm spheres in the tiny box (about 250 of them): a packing whose
/// void ratio one grain does not set.
std::string fine_sphere_library() {
  static const std::string path = [] {
    GenerateSettings s;
    s.curve.name = "fine";
    s.curve.points = {{0.015, 100, 0}, {0.0125, 50, 0}, {0.010, 0, 0}};
    s.gradation = model_gradation(s.curve, 0.010, FineTreatment::scalp);
    s.amount = amount_from_box(Vec3(0.08, 0.08, 0.06), 0.6 / 1.6, 2650);
    s.representation = Representation::sphere;
    s.build_all_modes = false;
    s.seed = 1;
    const std::string p = temp_dir("lib_fine_sphere") + ".polylib";
    write_library_file(generate_library(s).library, p);
    return p;
  }();
  return path;
}

double mean(const std::vector<ShearRecord>& rows, double ShearRecord::*field) {
  double s = 0;
  for (const ShearRecord& r : rows) s += r.*field;
  return s / rows.size();
}

}  // namespace

class ShearStudy : public ::testing::TestWithParam<Representation> {};

TEST_P(ShearStudy, AllStagesRunAndTheTwoMeasurementsAgree) {
  const ShearTestSpec spec = tiny_spec(library_file(GetParam()), {100});
  const ParticleLibrary lib = read_library_file(spec.library_path);
  const PreparedSample sample = prepare_sample(spec, lib, {});
  ASSERT_EQ(sample.particles, lib.particles.size());
  EXPECT_GT(sample.world.contact_count(), 0u);
  // Settled below the column it was placed in, above the box's floor.
  EXPECT_GT(sample.height, spec.box.lower_height);
  EXPECT_LT(sample.height, spec.box.height() * spec.placement_height_factor);
  const StressResult r = run_normal_stress(spec, sample, 100, {});
  ASSERT_TRUE(r.loading_converged) << r.failure;
  // Loaded at rest with no horizontal force on the upper box: the curve
  // starts at zero (within the criterion, 2 % of the plate stress).
  EXPECT_LT(std::abs(r.loading.shear_stress_kpa), 0.02 * r.loading.plate_stress_kpa);
  EXPECT_GT(r.loading.plate_bodies, 0);
  ASSERT_GT(r.series.size(), 10u);
  // The servo holds the plate at the normal stress: the median within 5 %,
  // four rows in five within 10 %, and the last row within 5 %. (Not the
  // mean: in a box of 26 grains a column that gives way drops the plate off
  // the sample for a few rows, and the servo catches it again; one draw of
  // the polyhedra had its plate at 7-90 kPa for 5 % of the rows, mean 91.7
  // kPa, median 99.5, energy balance error 0.009.)
  std::vector<double> plate;
  for (const ShearRecord& row : r.series) plate.push_back(row.plate_stress_kpa);
  std::sort(plate.begin(), plate.end());
  EXPECT_NEAR(plate[plate.size() / 2], 100, 5);
  const auto held = std::count_if(plate.begin(), plate.end(), [](double p) { return std::abs(p - 100) < 10; });
  EXPECT_GE(5 * held, 4 * static_cast<std::ptrdiff_t>(plate.size()));
  EXPECT_NEAR(r.series.back().plate_stress_kpa, 100, 5);
  // Shear stress from the box's walls equals the contact forces across the
  // shear plane, step by step, up to the upper half's inertia: their means
  // over the test agree within 5 % of the mean shear stress (plus 0.5 kPa).
  const double box = mean(r.series, &ShearRecord::box_shear_stress_now_kpa);
  const double plane = mean(r.series, &ShearRecord::plane_shear_stress_now_kpa);
  EXPECT_NEAR(box, plane, 0.05 * std::abs(box) + 0.5) << to_string(GetParam());
  // Walls are solids: spheres and polyhedra alike meet the bottom edge of an
  // upper wall, whose push is not horizontal, so the upper walls carry part
  // of the vertical load (wall_vertical_force); the balance below includes it.
  // The normal stress on the plane from the force balance of the upper half
  // (plate + upper walls + weight) equals the vertical contact forces across it.
  EXPECT_NEAR(mean(r.series, &ShearRecord::balance_normal_stress_now_kpa),
              mean(r.series, &ShearRecord::plane_normal_stress_now_kpa), 5.0);
  // Figures are finite and inside their physical ranges.
  EXPECT_GT(r.nominal.peak_shear_stress_kpa, 0);
  EXPECT_GT(r.void_ratio_after_loading, 0);
  EXPECT_LT(r.inertial_number, 1e-3);
  for (const ShearRecord& row : r.series) ASSERT_TRUE(std::isfinite(row.shear_stress_kpa));
}

INSTANTIATE_TEST_SUITE_P(Representations, ShearStudy,
                         ::testing::Values(Representation::sphere, Representation::clump,
                                           Representation::polyhedron),
                         [](const auto& info) { return to_string(info.param); });

// Radius expansion with the interparticle friction lowered (growth.friction):
// the grains reach full size at the growth's last step still moving, and
// restoring the friction at once locks them loose; with growth.relax_steps
// they go on at the growth's friction first and settle denser. About 250
// spheres of 10-15 mm, three placement seeds (one under the sanitizers): on
// the 31 spheres of the tiny library one perched grain sets the void ratio
// (measured there, one seed: 1.44 rough against 1.62 restored at once, and
// the reverse after a change in the last digit of the contact normals).
// Measured on these: restored at once 1.19 / 1.26 / 1.24, relaxed 1.15 /
// 1.22 / 1.18, growth at the material's friction 1.17 / 1.22 / 1.20; after a
// change in the last digits of the contact forces, restored at once 1.156 /
// 1.183 / 1.377, relaxed 1.146 / 1.222 / 1.181. One seed can go either way,
// so the test compares the mean over the seeds.
TEST(Preparation, RelaxingAtTheGrowthFrictionPacksDenser) {
  ShearTestSpec spec = tiny_spec(fine_sphere_library(), {100});
  const ParticleLibrary lib = read_library_file(spec.library_path);
  spec.placement_height_factor = 1.2;  // grown in the box
  spec.growth_steps = 4000;
  spec.growth_friction = 0;
  const std::vector<std::uint64_t> seeds = kSanitized ? std::vector<std::uint64_t>{1} : std::vector<std::uint64_t>{1, 2, 3};
  double sum_at_once = 0, sum_relaxed = 0;
  for (std::uint64_t seed : seeds) {
    spec.seed = seed;
    spec.relax_steps = 0;
    const PreparedSample at_once = prepare_sample(spec, lib, {});
    spec.relax_steps = 20000;
    const PreparedSample relaxed = prepare_sample(spec, lib, {});
    std::printf("seed %llu: void ratio restored at once %.4f, relaxed %.4f\n", static_cast<unsigned long long>(seed),
                at_once.void_ratio, relaxed.void_ratio);
    sum_at_once += at_once.void_ratio, sum_relaxed += relaxed.void_ratio;
    EXPECT_EQ(relaxed.growth_friction, 0);
    EXPECT_EQ(relaxed.world.settings().laws.material.friction, spec.material.friction);
  }
  EXPECT_LT(sum_relaxed, sum_at_once);
}

// The relaxation's steps count in growth_steps, and nothing is relaxed at the
// material's friction (the tiny library: only step counts and equality).
TEST(Preparation, RelaxationStepsCountAndNeedALowerFriction) {
  ShearTestSpec spec = tiny_spec(library_file(Representation::sphere), {100});
  const ParticleLibrary lib = read_library_file(spec.library_path);
  spec.placement_height_factor = 1.2;
  spec.growth_steps = 4000;
  spec.growth_friction = 0;
  // With the settling capped at one 500-step chunk, only counted relaxation
  // steps take growth_steps past growth + 500.
  spec.max_settle_steps = 500;
  spec.relax_steps = 0;
  const PreparedSample capped0 = prepare_sample(spec, lib, {});
  spec.relax_steps = 20000;
  const PreparedSample capped = prepare_sample(spec, lib, {});
  EXPECT_LE(capped0.growth_steps, spec.growth_steps + 500);
  EXPECT_GT(capped.growth_steps, spec.growth_steps + 500);
  // Nothing to relax at the material's friction: the same packing as without.
  spec.max_settle_steps = 60000;
  spec.growth_friction.reset();
  const PreparedSample rough = prepare_sample(spec, lib, {});
  spec.relax_steps = 0;
  const PreparedSample rough0 = prepare_sample(spec, lib, {});
  EXPECT_EQ(rough.growth_friction, spec.material.friction);
  EXPECT_EQ(rough.void_ratio, rough0.void_ratio);
  EXPECT_EQ(rough.growth_steps, rough0.growth_steps);
}

TEST(ShearRun, WritesEveryOutputAndRefusesToOverwrite) {
  ShearTestSpec spec = tiny_spec(library_file(Representation::sphere), {50, 100});
  spec.vtk_every = 1000;
  ShearRunOptions opt;
  opt.out_dir = temp_dir("run");
  opt.progress = false;
  fs::remove_all(opt.out_dir);
  const ShearRunResult r = run_shear_test(spec, opt);
  ASSERT_EQ(r.tests.size(), 2u);
  ASSERT_TRUE(r.has_fit);
  // Two points: the line passes through both.
  const double k = std::tan(r.mohr_coulomb.friction_angle_deg * M_PI / 180);
  for (const StressResult& t : r.tests)
    EXPECT_NEAR(r.mohr_coulomb.cohesion_kpa + k * t.nominal.normal_stress_at_peak_kpa, t.nominal.peak_shear_stress_kpa,
                1e-9);
  for (const char* f : {"summary.json", "stress_50kpa.csv", "stress_100kpa.csv", "shear_curves.svg", "dilation.svg",
                        "mohr_coulomb.svg", "prepared.vtp"})
    EXPECT_TRUE(fs::exists(fs::path(opt.out_dir) / f)) << f;
  // Every frame the ParaView collections name exists.
  for (const char* pvd : {"stress_50kpa.pvd", "stress_100kpa_forces.pvd"}) {
    std::ifstream in(fs::path(opt.out_dir) / pvd);
    ASSERT_TRUE(in) << pvd;
    std::string line;
    int frames = 0;
    while (std::getline(in, line)) {
      const auto at = line.find("file=\"");
      if (at == std::string::npos) continue;
      const std::string file = line.substr(at + 6, line.find('"', at + 6) - at - 6);
      EXPECT_TRUE(fs::exists(fs::path(opt.out_dir) / file)) << file;
      ++frames;
    }
    EXPECT_GE(frames, 2) << pvd;
  }
  EXPECT_FALSE(fs::exists(fs::path(opt.out_dir) / "checkpoints")) << "checkpoints of a finished run are removed";
  // Both area conventions are labelled in the summary, the CSV and the plots.
  const auto text = [&](const char* f) {
    std::ifstream in(fs::path(opt.out_dir) / f);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  for (const char* label : {"\"mohr_coulomb_corrected_area\"", "\"stresses_corrected_area\"",
                            "nominal L W (shear and normal stress)", "corrected W (L - d) (shear and normal stress)"})
    EXPECT_NE(text("summary.json").find(label), std::string::npos) << label;
  for (const char* col : {"shear_stress_nominal_kpa", "plate_stress_nominal_kpa", "shear_stress_corrected_kpa",
                          "plate_stress_corrected_kpa"})
    EXPECT_NE(text("stress_50kpa.csv").find(col), std::string::npos) << col;
  EXPECT_NE(text("mohr_coulomb.svg").find("corrected area"), std::string::npos);
  EXPECT_NE(text("shear_curves.svg").find("corrected area"), std::string::npos);
  const auto before = fs::last_write_time(fs::path(opt.out_dir) / "summary.json");
  EXPECT_THROW(run_shear_test(spec, opt), std::invalid_argument);
  EXPECT_EQ(fs::last_write_time(fs::path(opt.out_dir) / "summary.json"), before);

  // Single-stress runs merged give the same tests and fit as the joint run;
  // run without VTK output, they write no VTK file and the figures do not change.
  ShearRunOptions one = opt;
  ShearTestSpec no_vtk = spec;
  no_vtk.write_vtk = false;
  no_vtk.vtk_every = 0;
  std::vector<std::string> dirs;
  for (double s : {50.0, 100.0}) {
    one.out_dir = temp_dir("one_" + std::to_string(int(s)));
    one.stresses = {s};
    fs::remove_all(one.out_dir);
    run_shear_test(no_vtk, one);
    for (const auto& e : fs::recursive_directory_iterator(one.out_dir))
      EXPECT_TRUE(e.path().extension() != ".vtp" && e.path().extension() != ".pvd") << e.path();
    EXPECT_TRUE(fs::exists(fs::path(one.out_dir) / "summary.json"));
    dirs.push_back(one.out_dir);
  }
  const std::string merged_dir = temp_dir("merged");
  fs::remove_all(merged_dir);
  const ShearRunResult m = merge_shear_runs(dirs, merged_dir, false);
  ASSERT_EQ(m.tests.size(), 2u);
  // Each stress's run does not depend on which others ran beside it.
  for (int i = 0; i < 2; ++i) EXPECT_EQ(m.tests[i].nominal.peak_shear_stress_kpa, r.tests[i].nominal.peak_shear_stress_kpa);
  EXPECT_EQ(m.mohr_coulomb.friction_angle_deg, r.mohr_coulomb.friction_angle_deg);
  for (const auto& d : dirs) fs::remove_all(d);
  fs::remove_all(merged_dir);
  fs::remove_all(opt.out_dir);
}

TEST(ShearRun, RejectsAStressTheSceneDoesNotHave) {
  ShearTestSpec spec = tiny_spec(library_file(Representation::sphere), {50, 100});
  ShearRunOptions opt;
  opt.out_dir = temp_dir("bad");
  opt.stresses = {75};
  try {
    run_shear_test(spec, opt);
    FAIL() << "accepted --stress 75";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--stress 75"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(opt.out_dir));
}

TEST(ShearRun, ABlowUpInOneStressIsReportedAndTheOthersGoOn) {
  // 1 GPa on 1e6 N/m springs: the plate crushes the sample until an overlap
  // exceeds half a particle, and the engine stops that stress.
  const ShearTestSpec spec = tiny_spec(library_file(Representation::sphere), {50, 1e6});
  ShearRunOptions opt;
  opt.out_dir = temp_dir("blowup");
  opt.progress = false;
  fs::remove_all(opt.out_dir);
  const ShearRunResult r = run_shear_test(spec, opt);
  ASSERT_EQ(r.tests.size(), 2u);
  EXPECT_TRUE(r.tests[0].failure.empty()) << r.tests[0].failure;
  EXPECT_NE(r.tests[1].failure.find("stage loading"), std::string::npos) << r.tests[1].failure;
  EXPECT_NE(r.tests[1].failure.find("overlap"), std::string::npos) << r.tests[1].failure;
  EXPECT_EQ(r.failed(), 1u);
  EXPECT_FALSE(r.has_fit);  // one good stress is not a line
  bool warned = false;
  for (const std::string& w : r.warnings) warned |= w.find("failed and is left out") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_TRUE(fs::exists(fs::path(opt.out_dir) / "summary.json"));
  fs::remove_all(opt.out_dir);
}
