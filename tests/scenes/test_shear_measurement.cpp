// What the direct shear test reports, against truths it does not compute:
// the two area conventions and their fits from known forces and offsets
// (closed forms), the windowed peak of a synthetic noisy curve (its known
// peak and the window's error), loading on a layer of cubes (the manifold
// law's level-face stiffness, the void ratio of a known packing), and the
// bundled scenes against the libraries the quick start makes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <set>
#include <sstream>

#include "polydem/geometry/convex_shape.hpp"
#include "polydem/scenes/shear_run.hpp"
#include "polydem/scenes/shear_study.hpp"
#include "shear_fixtures.hpp"

using namespace polydem;
namespace fs = std::filesystem;

namespace {

/// The curve of one normal stress sigma [kPa] from known box forces: the
/// plate carries sigma L W, the upper box (mu sigma + c0) L W s(d), s rising
/// linearly to 1 at 2 mm and flat after, rows every h up to d_end.
std::vector<ShearRecord> known_curve(const ShearBox& box, double sigma, double mu, double c0, double h,
                                     double d_end) {
  std::vector<ShearRecord> rows;
  const double a = box.length * box.width;
  for (int i = 1; i * h <= d_end + 1e-12; ++i) {
    const double d = i * h;
    ShearRecord r;
    set_box_stresses(r, box, d, (mu * sigma + c0) * 1e3 * a * std::min(1.0, d / 0.002), sigma * 1e3 * a);
    r.plane_normal_stress_kpa = sigma;  // no wall force, no weight
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

// Shear and normal stress on one area: from a known wall force at known
// offsets, the main fit (both on L W) gives the force ratio and the cohesion
// exactly; the corrected fit (both on W (L - d)) the same ratio and the
// cohesion scaled by the mean L / (L - d) of the peak window. The former
// mixed convention (corrected shear over nominal normal stress) gives a ratio
// inflated by that factor, 8 % here.
TEST(ShearMeasurement, BothAreaConventionsFitTheKnownForces) {
  const ShearBox box{0.08, 0.06, 0.03, 0.03, 0.0};
  const double mu = 0.7, c0 = 12, h = 5e-5, d_end = 0.006;
  ShearTestSpec spec;
  spec.peak_window = 5e-4;
  spec.residual_fraction = 0.1;
  ShearRunResult run;
  for (double sigma : {50.0, 100.0, 150.0, 200.0}) {
    StressResult r;
    r.normal_stress_kpa = sigma;
    r.series = known_curve(box, sigma, mu, c0, h, d_end);
    read_stress_curves(r, spec);
    run.tests.push_back(r);
  }
  fit_strength(run);
  ASSERT_TRUE(run.has_fit);
  EXPECT_NEAR(std::tan(run.mohr_coulomb.friction_angle_deg * M_PI / 180), mu, 1e-9);
  EXPECT_NEAR(run.mohr_coulomb.cohesion_kpa, c0, 1e-8);
  EXPECT_NEAR(run.mohr_coulomb.r2, 1, 1e-12);
  // The corrected curve rises with 1 / (L - d) on the plateau: its peak is
  // the last full window, the rows with d >= d_end - window.
  double k = 0;
  int n = 0;
  for (int i = 1; i * h <= d_end + 1e-12; ++i)
    if (i * h >= d_end - spec.peak_window - 1e-12) k += box.length / (box.length - i * h), ++n;
  k /= n;
  EXPECT_GT(k, 1.05);
  EXPECT_NEAR(std::tan(run.mohr_coulomb_corrected.friction_angle_deg * M_PI / 180), mu, 1e-9);
  EXPECT_NEAR(run.mohr_coulomb_corrected.cohesion_kpa, c0 * k, 1e-8);
  for (const StressResult& t : run.tests) {
    EXPECT_NEAR(t.nominal.peak_shear_stress_kpa, mu * t.normal_stress_kpa + c0, 1e-9);
    EXPECT_NEAR(t.nominal.normal_stress_at_peak_kpa, t.normal_stress_kpa, 1e-9);
    EXPECT_NEAR(t.corrected.normal_stress_at_peak_kpa, t.normal_stress_kpa * k, 1e-9);
    EXPECT_NEAR(t.corrected.peak_shear_stress_kpa, (mu * t.normal_stress_kpa + c0) * k, 1e-9);
    EXPECT_NEAR(t.corrected.peak_shear_displacement_m, d_end - 0.5 * spec.peak_window, 1e-9);
    // Each row: the two stresses share the area, so their ratio is the forces'.
    for (const ShearRecord& r : t.series)
      EXPECT_NEAR(r.shear_stress_corrected_kpa / r.plate_stress_corrected_kpa, r.shear_force / r.plate_force, 1e-12);
  }
  // The corrected area is the halves' overlap: an offset at the start of
  // shearing (the loading's x servo) counts, in either direction.
  ShearRecord r;
  set_box_stresses(r, box, 0.002, 100, 1000, -0.001);
  EXPECT_NEAR(r.plate_stress_corrected_kpa, 1000 / (0.06 * (0.08 - 0.001)) * 1e-3, 1e-12);
  EXPECT_NEAR(r.plate_stress_kpa, 1000 / (0.06 * 0.08) * 1e-3, 1e-12);
  set_box_stresses(r, box, 0.002, 100, 1000, 0.001);
  EXPECT_NEAR(r.plate_stress_corrected_kpa, 1000 / (0.06 * (0.08 - 0.003)) * 1e-3, 1e-12);
}

// The windowed peak of a noisy curve: tau = tau_p (d / d_p) e^(1 - d / d_p)
// (peak 100 kPa at 3 mm) plus Gaussian noise of 20 kPa a row (the quick
// start's curves jump by 20-50 kPa between rows), a row every 0.01 mm. The
// 0.5 mm window holds 51 rows: its mean's error is 20 / sqrt(51) = 2.8 kPa,
// and the curve's own drop over it 100 (0.25 mm / 3 mm)^2 / 6 = 0.12 kPa. The
// largest of the windows' means errs upwards by a few of those errors; the
// largest single row is the peak plus about three noise sigmas.
TEST(ShearMeasurement, WindowedPeakOfANoisyCurveIsTheTruePeakWithinTheWindowsError) {
  const double tau_p = 100, d_p = 0.003, noise = 20, h = 1e-5, d_end = 0.008, window = 5e-4;
  const double window_error = noise / std::sqrt(51.0), curvature = tau_p * std::pow(0.5 * window / d_p, 2) / 6;
  auto truth = [&](double d) { return tau_p * d / d_p * std::exp(1 - d / d_p); };
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> gauss(0, noise);
    std::vector<double> d, tau, sigma;
    for (int i = 0; i * h <= d_end + 1e-12; ++i) {
      d.push_back(i * h);
      tau.push_back(truth(i * h) + gauss(rng));
      sigma.push_back(100 + 0.1 * gauss(rng));
    }
    const CurveFigures f = read_curve(d, tau, sigma, window, 0.1);
    EXPECT_NEAR(f.peak_shear_stress_kpa, tau_p, 4 * window_error + curvature) << "seed " << seed;
    EXPECT_NEAR(f.peak_shear_displacement_m, d_p, 1.5e-3) << "seed " << seed;
    EXPECT_NEAR(f.normal_stress_at_peak_kpa, 100, 1) << "seed " << seed;
    EXPECT_NEAR(f.peak_last - f.peak_first, 51u, 1u);
    // Residual: the mean over the last 10 % (7.2-8 mm, 81 rows) against the curve's mean there.
    double res = 0;
    int n = 0;
    for (double x : d)
      if (x >= 0.9 * d_end - 1e-12) res += truth(x), ++n;
    EXPECT_NEAR(f.residual_shear_stress_kpa, res / n, 4 * noise / std::sqrt(double(n))) << "seed " << seed;
    // The single largest row is far from the peak: the test can tell them apart.
    EXPECT_GT(*std::max_element(tau.begin(), tau.end()), tau_p + 1.5 * noise) << "seed " << seed;
  }
  // A curve shorter than the window: its mean; no rows: zeros.
  const CurveFigures s = read_curve({0, 1e-4, 2e-4}, {1, 2, 6}, {5, 5, 5}, 1e-3, 0.1);
  EXPECT_DOUBLE_EQ(s.peak_shear_stress_kpa, 3);
  EXPECT_DOUBLE_EQ(read_curve({}, {}, {}, 1e-3, 0.1).peak_shear_stress_kpa, 0);
}

using polydem::test::cube;

// Loading a layer of 4 x 4 cubes (edge a, 1 mm apart) standing on the floor,
// manifold law: each cube meets the plate face on, with four contact records
// that share its force (stiffness 4^(1/4) kn, docs/dynamics.md). The servo
// measures that stiffness (16 x 1.41 kn), the loading meets every criterion,
// and the void ratio to the plate is the packing's: L W h / (16 a^3) - 1 with
// h = a less the plate's and the floor's overlap F / (1.41 kn).
TEST(ShearMeasurement, LoadingACubeLayerMeetsItsCriteriaWithTheMeasuredStiffness) {
  const double a = 0.019, kn = 1e6, sigma = 100;
  ShearTestSpec spec;
  spec.source = "cube layer";
  spec.box = {0.08, 0.08, 0.01, 0.04, 0.0};
  spec.law = ContactLaw::manifold;
  spec.material.kn = kn;
  spec.material.friction = 0.4;
  spec.normal_stress_kpa = {sigma};
  spec.max_shear_displacement = 1e-4;
  spec.peak_window = 5e-5;
  spec.servo_hold_steps = 500;
  spec.max_loading_steps = 20000;
  spec.threads = 1;
  PreparedSample s;
  WorldSettings ws;
  ws.laws.law = spec.law;
  ws.laws.material = spec.material;
  ws.gravity = Vec3(0, 0, -spec.gravity);
  ws.threads = 1;
  s.world.set_settings(ws);
  s.walls = add_shear_box(s.world, spec.box, preparation_wall_top(spec.box, 0.1), 0.0, a);
  const std::uint32_t shape = s.world.add_shape(cube(a));
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      s.world.add_polyhedron(shape, s.world.polyhedron_mass(shape, spec.material.density),
                             Vec3(0.01 + 0.02 * i, 0.01 + 0.02 * j, 0.5 * a));
  s.representation = Representation::polyhedron;
  s.particles = 16;
  s.solid_volume = 16 * a * a * a;
  s.d50 = s.d_max = a;
  s.dt = 0.2 * s.world.estimate_time_step().critical;
  s.height = a;
  const StressResult r = run_normal_stress(spec, s, sigma, {});
  ASSERT_TRUE(r.failure.empty()) << r.failure;
  ASSERT_TRUE(r.loading_converged);
  EXPECT_EQ(r.loading.plate_bodies, 16);
  EXPECT_GE(r.loading.plate_contacts, 32);  // more records than bodies: what the former gain counted
  EXPECT_NEAR(r.loading.plate_stiffness, 16 * std::pow(4.0, 0.25) * kn, 0.05 * 16 * std::pow(4.0, 0.25) * kn);
  EXPECT_LT(r.loading.stress_error, spec.servo_tolerance);
  EXPECT_LT(r.loading.plate_speed_ratio, spec.loading_velocity_fraction);
  EXPECT_LT(r.loading.horizontal_force_ratio, spec.loading_horizontal_fraction);
  EXPECT_NEAR(r.loading.shear_stress_kpa, 0, 0.02 * sigma);
  const double f = sigma * 1e3 * 0.08 * 0.08 / 16, overlap = f / (std::pow(4.0, 0.25) * kn);
  const double e = 0.08 * 0.08 * (a - 2 * overlap) / (16 * a * a * a) - 1;
  EXPECT_NEAR(r.void_ratio_after_loading, e, 2e-3 * (1 + e));
  EXPECT_GT(std::abs(r.void_ratio_after_loading - (0.08 * 0.08 * a / (16 * a * a * a) - 1)), 2e-3 * 0.5)
      << "the overlap is resolved: the check tells the plate from the cubes' unloaded top";
}

// A loading that cannot meet its criteria within loading.max_steps fails that
// stress by name: nothing is sheared, the summary says which criterion.
TEST(ShearMeasurement, HittingTheLoadingCapIsAFailureOfThatStress) {
  const double a = 0.019;
  ShearTestSpec spec;
  spec.source = "cube layer";
  spec.box = {0.08, 0.08, 0.01, 0.04, 0.0};
  spec.normal_stress_kpa = {100};
  spec.max_shear_displacement = 1e-4;
  spec.peak_window = 5e-5;
  spec.servo_hold_steps = 500;
  spec.max_loading_steps = 600;  // the plate has not reached the cubes
  spec.threads = 1;
  PreparedSample s;
  WorldSettings ws;
  ws.laws.law = spec.law;
  ws.threads = 1;
  s.world.set_settings(ws);
  s.walls = add_shear_box(s.world, spec.box, preparation_wall_top(spec.box, 0.1), 0.0, a);
  const std::uint32_t shape = s.world.add_shape(cube(a));
  s.world.add_polyhedron(shape, s.world.polyhedron_mass(shape, 2650), Vec3(0.04, 0.04, 0.5 * a));
  s.particles = 1;
  s.solid_volume = a * a * a;
  s.d50 = s.d_max = a;
  s.dt = 0.2 * s.world.estimate_time_step().critical;
  s.height = 2 * a;  // the plate starts a above the cube
  const StressResult r = run_normal_stress(spec, s, 100, {});
  EXPECT_FALSE(r.loading_converged);
  EXPECT_NE(r.failure.find("stage loading"), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("loading.max_steps = 600"), std::string::npos) << r.failure;
  EXPECT_TRUE(r.series.empty());
}

// Every bundled scene names a library that scripts/quickstart makes (the
// scene then runs as written after the quick start).
TEST(ShearMeasurement, TheQuickStartMakesEveryLibraryTheBundledScenesName) {
  const fs::path root(POLYDEM_SOURCE_DIR);
  std::ifstream in(root / "scripts" / "quickstart");
  ASSERT_TRUE(in);
  std::stringstream text;
  text << in.rdbuf();
  std::set<std::string> made;
  const std::string script = text.str();
  const std::regex out_arg("-o \"([^\"]+\\.polylib)\"");
  for (auto it = std::sregex_iterator(script.begin(), script.end(), out_arg); it != std::sregex_iterator(); ++it) {
    const std::string p = (*it)[1];
    if (p.find("$rep") == std::string::npos) made.insert(p);
    for (const char* rep : {"polyhedron", "sphere", "clump"})
      made.insert(std::regex_replace(p, std::regex("\\$rep"), rep));
  }
  int scenes = 0;
  for (const auto& e : fs::directory_iterator(root / "samples" / "shear")) {
    if (e.path().extension() != ".toml") continue;
    const ShearTestSpec s = read_shear_test_spec(e.path().string());
    const std::string rel = fs::path(s.library_path).lexically_relative(root).string();
    EXPECT_TRUE(made.count(rel)) << e.path() << " names " << rel << ", which scripts/quickstart does not make";
    ++scenes;
  }
  EXPECT_GE(scenes, 6);
}

namespace polydem {
namespace {

// The plate's path of a sample that first contracts, then dilates past its
// start, sinks a little and rises again: the highest rise above the start,
// the deepest sinking below it, and the largest rise above the lowest point
// before (not above a later, higher low).
TEST(ShearMeasurement, DilationAndContractionFromThePlatesPath) {
  const double path_mm[] = {0, -1, -2, -1.5, -0.5, 0.5, 0.2, 0.8, -0.3, 0.1};
  StressResult r;
  for (int i = 0; i < 10; ++i) {
    ShearRecord rec;
    rec.shear_displacement = 1e-4 * (i + 1);
    rec.shear_stress_kpa = rec.shear_stress_corrected_kpa = 10;
    rec.plate_stress_kpa = rec.plate_stress_corrected_kpa = 50;
    rec.vertical_displacement = 1e-3 * path_mm[i];
    r.series.push_back(rec);
  }
  ShearTestSpec spec;
  spec.peak_window = 2e-4;
  read_stress_curves(r, spec);
  EXPECT_NEAR(r.max_dilation_m, 0.8e-3, 1e-15);
  EXPECT_NEAR(r.max_contraction_m, 2e-3, 1e-15);
  EXPECT_NEAR(r.dilation_after_contraction_m, 2.8e-3, 1e-15);
}

}  // namespace
}  // namespace polydem
