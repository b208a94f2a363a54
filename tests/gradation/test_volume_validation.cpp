// The paper's Eq. 5-13 evaluated independently, and the validation study's
// consistency (one plane: exact caps; thread-count independence; CLI JSON).
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "polydem/gradation/volume_validation.hpp"

using namespace polydem;

TEST(PaperEstimate, ReproducesThePapersFigures) {
  // Mean zeta of {0.3, 0.4, 0.5} is 0.4, so |OF| = 0.6 R (the paper's value).
  const PaperEstimate e = paper_estimate(0.4, 3);
  EXPECT_NEAR(std::sin(e.alpha), 0.6, 1e-15);
  EXPECT_NEAR(std::sin(e.beta), 0.8, 1e-15);
  // The paper: P3 = 28.87 %.
  EXPECT_NEAR(e.p3, 0.2887, 5e-5);
  // p_cut is the circular segment cut off by a chord at distance 0.6 R:
  // (theta - sin theta) / (2 pi) with cos(theta / 2) = 0.6.
  const double theta = 2 * std::acos(0.6);
  EXPECT_NEAR(e.p_cut, (theta - std::sin(theta)) / (2 * std::numbers::pi), 1e-15);
  EXPECT_NEAR(e.p_all, 3 * e.p_cut, 1e-15);
  EXPECT_NEAR(e.p_corrected, 0.8 * e.p_all, 1e-15);
}

TEST(PaperEstimate, CapFractionMatchesSphericalCap) {
  for (double z : {0.1, 0.4, 1.0}) {
    const double h = z, V = 4.0 / 3.0 * std::numbers::pi;
    EXPECT_NEAR(cap_volume_fraction(z), std::numbers::pi * h * h * (3 - h) / 3 / V, 1e-15);
  }
  EXPECT_DOUBLE_EQ(cap_volume_fraction(1.0), 0.5);
}

namespace {
ValidationSpec small_spec(int planes) {
  ValidationSpec s;
  s.particles = 120;
  s.particle.sphere.resolution = 1;
  s.particle.cuts.plane_count = planes;
  return s;
}
}  // namespace

TEST(VolumeValidation, OnePlaneRemovesExactlyOneCap) {
  // With one plane the curved body loses exactly one cap: the mean removed
  // fraction is the sample mean of zeta^2 (3 - zeta) / 4 over the drawn zetas,
  // which for a large sample approaches the set mean (0.1070 for {0.3,0.4,0.5}).
  ValidationSpec s = small_spec(1);
  s.particles = 600;
  const ValidationResult r = run_volume_validation(s);
  const double expected = (cap_volume_fraction(0.3) + cap_volume_fraction(0.4) + cap_volume_fraction(0.5)) / 3;
  EXPECT_NEAR(r.independent_caps, expected, 1e-15);
  // Sampling sd of the cap fraction over the set is 0.038; 600 draws: se 0.0016.
  EXPECT_NEAR(r.curved_removed.mean, expected, 0.0065);
  // Planes are snapped to a 2^-30 R grid, which moves a cap by < 1e-8 relative.
  EXPECT_GE(r.curved_removed.min, cap_volume_fraction(0.3) * (1 - 1e-8));
  EXPECT_LE(r.curved_removed.max, cap_volume_fraction(0.5) * (1 + 1e-8));
  EXPECT_DOUBLE_EQ(r.mean_effective_cuts, 1.0);
}

TEST(VolumeValidation, OverlapMakesRemovalSubadditive) {
  const ValidationResult r = run_volume_validation(small_spec(3));
  EXPECT_LT(r.curved_removed.mean, r.independent_caps);
  EXPECT_GT(r.curved_removed.mean, 0.0);
  // The inscribed tessellation's caps are flatter than the ball's: the
  // polyhedra lose less than the curved bodies, but not much less (42 vertices).
  EXPECT_LT(r.removed.mean, r.curved_removed.mean);
  EXPECT_GT(r.removed.mean, 0.8 * r.curved_removed.mean);
}

TEST(VolumeValidation, IndependentOfThreadCount) {
  const ValidationSpec s = small_spec(3);
  ValidationResult one, many;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = run_volume_validation(s);
  }
  many = run_volume_validation(s);
  EXPECT_EQ(one.removed.mean, many.removed.mean);
  EXPECT_EQ(one.removed.sd, many.removed.sd);
  EXPECT_EQ(one.curved_removed.mean, many.curved_removed.mean);
}

TEST(PolygenValidate, JsonHasTheDocumentedKeys) {
  const std::string out = std::string(POLYDEM_BINARY_DIR) + "/validate_test.json";
  const std::string cmd = std::string(POLYDEM_BINARY_DIR) + "/bin/polygen validate --json -n 40 --resolution 1 > " + out;
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key : {"p_cut", "p_all", "p_corrected", "removed_mean", "removed_sd", "curved_removed_mean",
                          "implied_coefficient"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_NEAR(j["p_corrected"].get<double>(), 0.8 * j["p_all"].get<double>(), 1e-12);
  std::remove(out.c_str());
}

TEST(PolygenValidate, BadInputExitsWithCode2) {
  const std::string bin = std::string(POLYDEM_BINARY_DIR) + "/bin/polygen validate ";
  for (const char* args : {"--zeta 0.3,1.5", "--planes 0", "--normals sideways", "--zeta 0"}) {
    const int status = std::system((bin + args + " > /dev/null 2>&1").c_str());
    ASSERT_TRUE(WIFEXITED(status)) << args;
    EXPECT_EQ(WEXITSTATUS(status), 2) << args;
  }
}
