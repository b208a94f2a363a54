// The run around the stages (scenes/shear_run.hpp): stresses run side by side
// without changing what each measures, and a run directory is left only by a
// run that got going.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "polydem/io/library.hpp"
#include "polydem/scenes/shear_run.hpp"
#include "shear_fixtures.hpp"

using namespace polydem;
namespace fs = std::filesystem;

namespace {

const std::string& sphere_library() {
  static const std::string path = [] {
    const std::string p = test::temp_path("run_lib_sphere") + ".polylib";
    write_library_file(test::tiny_library(Representation::sphere), p);
    return p;
  }();
  return path;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(ShearRun, StressesComeBackInTheirOrderAndAlikeAtAnyThreadCount) {
  // The scene's order (not sorted), once one stress at a time on one thread
  // and once both side by side (two TBB tasks of two engine threads each).
  ShearTestSpec spec = test::tiny_spec(sphere_library(), {100, 50});
  spec.write_vtk = false;
  spec.vtk_every = 0;
  std::vector<ShearRunResult> runs;
  for (int threads : {1, 4}) {
    spec.threads = threads;
    ShearRunOptions opt;
    opt.out_dir = test::temp_path("run_threads_" + std::to_string(threads));
    opt.progress = false;
    fs::remove_all(opt.out_dir);
    runs.push_back(run_shear_test(spec, opt));
    fs::remove_all(opt.out_dir);
  }
  for (const ShearRunResult& r : runs) {
    ASSERT_EQ(r.tests.size(), 2u);
    EXPECT_EQ(r.tests[0].normal_stress_kpa, 100);
    EXPECT_EQ(r.tests[1].normal_stress_kpa, 50);
  }
  for (std::size_t k = 0; k < 2; ++k) {
    const StressResult &a = runs[0].tests[k], &b = runs[1].tests[k];
    EXPECT_TRUE(a.failure.empty() && b.failure.empty()) << a.failure << b.failure;
    EXPECT_TRUE(same_bits(a.max_dilation_m, b.max_dilation_m)) << k;
    EXPECT_EQ(a.steps, b.steps) << k;
    // Every record of the curve, bit for bit (the figures follow from it).
    ASSERT_EQ(a.series.size(), b.series.size()) << k;
    ASSERT_FALSE(a.series.empty());
    for (std::size_t i = 0; i < a.series.size(); ++i) {
      const ShearRecord &x = a.series[i], &y = b.series[i];
      ASSERT_TRUE(same_bits(x.shear_stress_kpa, y.shear_stress_kpa) && same_bits(x.plate_stress_kpa, y.plate_stress_kpa) &&
                  same_bits(x.vertical_displacement, y.vertical_displacement))
          << "stress " << k << ", record " << i;
    }
  }
}

TEST(ShearRun, AFailureBeforeTheFirstStepLeavesNoRunDirectory) {
  const std::string root = test::temp_path("run_early_failure");
  fs::remove_all(root);
  ShearTestSpec good = test::tiny_spec(sphere_library(), {50});
  good.write_vtk = false;
  good.vtk_every = 0;
  ShearRunOptions opt;
  opt.progress = false;

  // A library that does not open, into a directory (and parent) the run makes.
  ShearTestSpec missing = good;
  missing.library_path = root + "/no-such.polylib";
  opt.out_dir = root + "/new/run";
  EXPECT_THROW(run_shear_test(missing, opt), std::invalid_argument);
  EXPECT_FALSE(fs::exists(root)) << "the run's directory and the parent it made are removed";

  // A box too small to place the sample in, into a directory that was there:
  // it stays, as empty as it was.
  ShearTestSpec cramped = good;
  cramped.box.length = cramped.box.width = 0.01;
  opt.out_dir = root + "/existing";
  fs::create_directories(opt.out_dir);
  EXPECT_THROW(run_shear_test(cramped, opt), std::invalid_argument);
  ASSERT_TRUE(fs::is_directory(opt.out_dir));
  EXPECT_TRUE(fs::is_empty(opt.out_dir)) << "checkpoints/run.json left behind";

  // The next try needs no --force and is not told of an unfinished run.
  const ShearRunResult r = run_shear_test(good, opt);
  ASSERT_EQ(r.tests.size(), 1u);
  EXPECT_TRUE(fs::exists(fs::path(opt.out_dir) / "summary.json"));
  EXPECT_FALSE(fs::exists(fs::path(opt.out_dir) / "checkpoints"));

  // A refused resume changes nothing either.
  ShearRunOptions resume = opt;
  resume.resume = true;
  EXPECT_THROW(run_shear_test(good, resume), std::invalid_argument);
  EXPECT_TRUE(fs::exists(fs::path(opt.out_dir) / "summary.json"));
  fs::remove_all(root);
}

TEST(ShearRun, PreparedSampleCsvHoldsEveryGrainAtItsSizeAndMass) {
  // output.sample_csv: one row per grain of the prepared sample, for a second
  // code to start from; each sphere's mass is the density's 4/3 pi r^3.
  ShearTestSpec spec = test::tiny_spec(sphere_library(), {50});
  spec.write_vtk = false;
  spec.vtk_every = 0;
  spec.write_sample_csv = true;
  ShearRunOptions opt;
  opt.progress = false;
  opt.out_dir = test::temp_path("run_sample_csv");
  fs::remove_all(opt.out_dir);
  const ShearRunResult r = run_shear_test(spec, opt);
  std::ifstream in(fs::path(opt.out_dir) / "prepared.csv");
  ASSERT_TRUE(in.good());
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("body,shape,x_m,y_m,z_m,qw,qx,qy,qz,radius_m,mass_kg", 0), 0u) << line;
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 14u) << line;
    EXPECT_EQ(f[1], "sphere");
    const double x = std::stod(f[2]), y = std::stod(f[3]), z = std::stod(f[4]), rad = std::stod(f[9]);
    const double mass = std::stod(f[10]);
    EXPECT_NEAR(mass, spec.material.density * 4.0 / 3.0 * std::numbers::pi * rad * rad * rad, 1e-12 * mass);
    EXPECT_GT(x, 0);
    EXPECT_LT(x, spec.box.length);
    EXPECT_GT(y, 0);
    EXPECT_LT(y, spec.box.width);
    EXPECT_GT(z, 0);
    ++rows;
  }
  EXPECT_EQ(rows, r.sample_info.particles);
  fs::remove_all(opt.out_dir);
}
