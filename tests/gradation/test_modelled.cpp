// Fine-fraction treatments, the paper's correction and the target amount
// against numbers computed by hand for Table 1.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "polydem/gradation/amount.hpp"
#include "polydem/gradation/modelled.hpp"
#include "polydem/gradation/paper_correction.hpp"
#include "polydem/gradation/size_draw.hpp"

using namespace polydem;

namespace {

void expect_classes(const ModelledGradation& g, const std::vector<std::array<double, 3>>& expected) {
  ASSERT_EQ(g.classes.size(), expected.size());
  double sum = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(g.classes[i].upper, expected[i][0] * 1e-3, 1e-15) << i;
    EXPECT_NEAR(g.classes[i].lower, expected[i][1] * 1e-3, 1e-15) << i;
    EXPECT_NEAR(g.classes[i].fraction, expected[i][2], 1e-14) << i;
    sum += g.classes[i].fraction;
  }
  EXPECT_NEAR(sum, 1.0, 1e-14);
}

}  // namespace

TEST(ModelledGradation, ScalpTable1At10mm) {
  const ModelledGradation g = model_gradation(table1_gradation(), 0.010, FineTreatment::scalp);
  // 100 - 52 = 48 % is modelled: 60-50: 5/48, 50-40: 5/48, 40-20: 20/48, 20-10: 18/48.
  expect_classes(g, {{60, 50, 5.0 / 48}, {50, 40, 5.0 / 48}, {40, 20, 20.0 / 48}, {20, 10, 18.0 / 48}});
  EXPECT_NEAR(g.fine_fraction, 0.52, 1e-15);
  EXPECT_EQ(g.size_divisor, 1);
  EXPECT_NEAR(g.classes[2].curve_fraction, 0.20, 1e-15);
}

TEST(ModelledGradation, SubstituteRedistributesFinesInProportion) {
  const ModelledGradation g = model_gradation(table1_gradation(), 0.010, FineTreatment::substitute);
  // f_i = c_i + 0.52 c_i / 0.48: 0.05 + 0.052/0.96 = 0.1041666..., etc.
  expect_classes(g, {{60, 50, 0.05 + 0.52 * 0.05 / 0.48},
                     {50, 40, 0.05 + 0.52 * 0.05 / 0.48},
                     {40, 20, 0.20 + 0.52 * 0.20 / 0.48},
                     {20, 10, 0.18 + 0.52 * 0.18 / 0.48}});
  EXPECT_NEAR(g.classes[0].fraction, 5.0 / 48, 1e-15);
}

TEST(ModelledGradation, CutOffBetweenSieves) {
  const ModelledGradation g = model_gradation(table1_gradation(), 0.015, FineTreatment::scalp);
  // P(15 mm) = 52 + 18 ln 1.5 / ln 2 = 62.529325013; modelled 37.470674987 %.
  const double p15 = 52 + 18 * std::log(1.5) / std::log(2.0), m = 100 - p15;
  EXPECT_NEAR(p15, 62.529325013, 1e-9);
  expect_classes(g, {{60, 50, 5 / m}, {50, 40, 5 / m}, {40, 20, 20 / m}, {20, 15, (70 - p15) / m}});
}

TEST(ModelledGradation, ScaleIsASimilarGradation) {
  // 5 mm maps to 10 mm: k = 0.5, sizes doubled; 40 % finer than 5 mm dropped.
  ModelledGradation g = model_gradation(table1_gradation(), 0.010, FineTreatment::scale, 0.005);
  EXPECT_NEAR(g.size_divisor, 0.5, 1e-15);
  EXPECT_NEAR(g.fine_fraction, 0.40, 1e-15);
  expect_classes(g, {{120, 100, 5.0 / 60}, {100, 80, 5.0 / 60}, {80, 40, 20.0 / 60}, {40, 20, 18.0 / 60},
                     {20, 10, 12.0 / 60}});
  // Default: the finest sieve (0.075 mm) maps to d_min; 7 % stays unmodelled.
  g = model_gradation(table1_gradation(), 0.010, FineTreatment::scale);
  EXPECT_NEAR(g.size_divisor, 0.0075, 1e-15);
  ASSERT_EQ(g.classes.size(), 8u);
  EXPECT_NEAR(g.classes.front().upper, 8.0, 1e-12);
  EXPECT_NEAR(g.classes.back().fraction, 10.0 / 93, 1e-14);
  EXPECT_NEAR(g.classes[4].fraction, 12.0 / 93, 1e-14);
}

TEST(ModelledGradation, RejectsCutOffOutsideTheCurve) {
  EXPECT_THROW(model_gradation(table1_gradation(), 0.070, FineTreatment::scalp), GradationError);
  EXPECT_THROW(model_gradation(table1_gradation(), 0.060, FineTreatment::scalp), GradationError);
  EXPECT_THROW(model_gradation(table1_gradation(), 0.00001, FineTreatment::scalp), GradationError);
  EXPECT_THROW(model_gradation(table1_gradation(), -0.01, FineTreatment::scalp), GradationError);
  EXPECT_THROW(model_gradation(table1_gradation(), 0.010, FineTreatment::scale, 0.1), GradationError);
  try {
    model_gradation(table1_gradation(), 0.070, FineTreatment::scalp);
  } catch (const GradationError& e) {
    EXPECT_NE(std::string(e.what()).find("70 mm"), std::string::npos) << e.what();
  }
}

TEST(PaperCorrection, Table1NumbersByHand) {
  // zeta in {0.3, 0.4, 0.5}: |OF| = 0.6 R. The segment beyond a chord at 0.6 R
  // has area R^2 (acos 0.6 - 0.6 * 0.8) = 0.4472952 R^2, so P_cut = 0.1423785,
  // P_all = 3 P_cut = 0.4271355 and P = 0.8 P_all = 0.3417084.
  const PaperCorrection c = paper_correction(0.4, 3, 0.8);
  const double segment = std::acos(0.6) - 0.48;
  EXPECT_NEAR(c.p_cut, segment / std::numbers::pi, 1e-14);
  EXPECT_NEAR(c.p_cut, 0.1423785, 1e-7);
  EXPECT_NEAR(c.p_all, 0.4271355, 1e-7);
  EXPECT_NEAR(c.p, 0.3417084, 1e-7);
  EXPECT_NEAR(c.inflation(), 1 / (1 - 0.3417084), 1e-6);
  EXPECT_NEAR(c.p3, 0.2887, 1e-4);  // the paper: 28.87 %
  EXPECT_THROW(paper_correction(1.5, 3), std::invalid_argument);
  EXPECT_THROW(paper_correction(0.9, 10), std::invalid_argument);  // would remove more than everything
}

TEST(SolidAmount, BoxAndVoidRatio) {
  // 0.3 x 0.3 x 0.2 m at e = 0.35: V_s = 0.018 / 1.35 = 0.0133333 m^3, 35.333 kg.
  const SolidAmount a = amount_from_box(parse_box("0.3x0.3x0.2"), porosity_from_void_ratio(0.35), 2650);
  EXPECT_NEAR(a.solid_volume, 0.018 / 1.35, 1e-15);
  EXPECT_NEAR(a.solid_mass, 2650 * 0.018 / 1.35, 1e-11);
  EXPECT_NEAR(amount_from_box(Vec3(1, 1, 1), 0.4, 1000).solid_mass, 600, 1e-12);
  EXPECT_NEAR(amount_from_mass(26.5, 2650).solid_volume, 0.01, 1e-15);
  EXPECT_THROW(amount_from_mass(-1, 2650), std::invalid_argument);
  EXPECT_THROW(amount_from_mass(1, 0), std::invalid_argument);
  EXPECT_THROW(amount_from_box(Vec3(1, 1, 1), 1.0, 2650), std::invalid_argument);
  EXPECT_THROW(amount_from_box(Vec3(1, 1, 1), -0.1, 2650), std::invalid_argument);
  EXPECT_THROW(amount_from_box(Vec3(1, 0, 1), 0.3, 2650), std::invalid_argument);
  EXPECT_THROW(porosity_from_void_ratio(-0.1), std::invalid_argument);
  EXPECT_THROW(parse_box("0.3x0.3"), std::invalid_argument);
  EXPECT_THROW(parse_box("0.3x0.3x-1"), std::invalid_argument);
  EXPECT_THROW(parse_box("0.3x0.3x0.2x1"), std::invalid_argument);
}

TEST(SizeDraw, DistributionsInsideTheClass) {
  const double a = 0.010, b = 0.020;
  Random rng(7);
  const int n = 200000;
  const double mid = std::sqrt(a * b);
  double mass_low = 0, mass_all = 0, count_low_log = 0;
  double sum_uniform = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    const double d = size_from_uniform(u, a, b, WithinClass::mass_log);
    ASSERT_GE(d, a);
    ASSERT_LT(d, b);
    mass_all += d * d * d;
    if (d < mid) mass_low += d * d * d;
    if (size_from_uniform(u, a, b, WithinClass::log_uniform) < mid) ++count_low_log;
    sum_uniform += size_from_uniform(u, a, b, WithinClass::uniform);
  }
  EXPECT_NEAR(mass_low / mass_all, 0.5, 0.01);     // mass-log: half the mass below the log midpoint
  EXPECT_NEAR(count_low_log / n, 0.5, 0.01);       // log-uniform: half the count below it
  EXPECT_NEAR(sum_uniform / n, 0.015, 0.0001);     // uniform: mean at the midpoint
}
