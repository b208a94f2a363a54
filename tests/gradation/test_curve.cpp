// Gradation curves: reading CSV and TOML, rejecting bad curves with messages
// that name the file, the line and the value.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "polydem/gradation/curve.hpp"

using namespace polydem;

namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("polydem_curve_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string error_of(const std::string& path) {
  try {
    read_gradation(path);
  } catch (const GradationError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(GradationCurve, Table1SamplesMatchThePaper) {
  for (const char* ext : {"csv", "toml"}) {
    const GradationCurve c = read_gradation(std::string(POLYDEM_SOURCE_DIR) + "/samples/gradation/table1." + ext);
    const double sizes[] = {60, 50, 40, 20, 10, 5, 2, 0.5, 0.075};
    const double passing[] = {100, 95, 90, 70, 52, 40, 25, 17, 7};
    ASSERT_EQ(c.points.size(), 9u) << ext;
    for (int i = 0; i < 9; ++i) {
      EXPECT_DOUBLE_EQ(c.points[i].size, sizes[i] * 1e-3) << ext;
      EXPECT_EQ(c.points[i].passing, passing[i]) << ext;
      EXPECT_GT(c.points[i].line, 0) << ext;
    }
  }
}

TEST(GradationCurve, PassingIsLogLinearBetweenSieves) {
  const GradationCurve c = table1_gradation();
  EXPECT_DOUBLE_EQ(c.passing_at(0.010), 52);
  EXPECT_DOUBLE_EQ(c.passing_at(0.060), 100);
  // Halfway between 10 and 20 mm on a log axis: sqrt(200) mm -> (52 + 70) / 2.
  EXPECT_NEAR(c.passing_at(std::sqrt(200.0) * 1e-3), 61.0, 1e-12);
  // 15 mm: 52 + 18 ln(1.5) / ln(2) = 62.5293...
  EXPECT_NEAR(c.passing_at(0.015), 62.52932501, 1e-7);
  EXPECT_THROW(c.passing_at(0.070), GradationError);
  EXPECT_THROW(c.passing_at(0.00005), GradationError);
}

TEST(GradationCurve, CsvErrorsNameFileLineAndValue) {
  std::string e = error_of(write_temp("nonmono.csv", "size_mm,passing_percent\n60,100\n40,90\n50,95\n"));
  EXPECT_NE(e.find("nonmono.csv:4"), std::string::npos) << e;
  EXPECT_NE(e.find("50 mm"), std::string::npos) << e;
  EXPECT_NE(e.find("decreasing"), std::string::npos) << e;

  e = error_of(write_temp("range.csv", "60,100\n40,120\n"));
  EXPECT_NE(e.find("range.csv:2"), std::string::npos) << e;
  EXPECT_NE(e.find("120"), std::string::npos) << e;
  EXPECT_NE(e.find("[0, 100]"), std::string::npos) << e;

  e = error_of(write_temp("rising.csv", "60,100\n40,80\n20,85\n"));
  EXPECT_NE(e.find("rising.csv:3"), std::string::npos) << e;
  EXPECT_NE(e.find("decrease"), std::string::npos) << e;

  e = error_of(write_temp("zero.csv", "60,100\n0,10\n"));
  EXPECT_NE(e.find("zero.csv:2"), std::string::npos) << e;
  EXPECT_NE(e.find("positive"), std::string::npos) << e;

  e = error_of(write_temp("text.csv", "60,100\n40,abc\n"));
  EXPECT_NE(e.find("text.csv:2"), std::string::npos) << e;
  EXPECT_NE(e.find("abc"), std::string::npos) << e;

  e = error_of(write_temp("top.csv", "60,95\n40,80\n"));
  EXPECT_NE(e.find("100 %"), std::string::npos) << e;

  e = error_of(write_temp("one.csv", "60,100\n"));
  EXPECT_NE(e.find("at least 2"), std::string::npos) << e;

  e = error_of("/nonexistent/dir/g.csv");
  EXPECT_NE(e.find("cannot open"), std::string::npos) << e;
  e = error_of(write_temp("g.txt", "60,100\n"));
  EXPECT_NE(e.find(".csv or .toml"), std::string::npos) << e;
}

TEST(GradationCurve, TomlErrorsNameKeyAndLine) {
  std::string e = error_of(write_temp("len.toml", "sizes_mm = [60, 40]\npassing_percent = [100]\n"));
  EXPECT_NE(e.find("len.toml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("passing_percent"), std::string::npos) << e;

  e = error_of(write_temp("missing.toml", "sizes_mm = [60, 40]\n"));
  EXPECT_NE(e.find("passing_percent"), std::string::npos) << e;

  e = error_of(write_temp("str.toml", "sizes_mm = [60, \"x\"]\npassing_percent = [100, 50]\n"));
  EXPECT_NE(e.find("sizes_mm[1]"), std::string::npos) << e;

  e = error_of(write_temp("bad.toml", "[gradation]\nsizes_mm = [60, 40, 50]\npassing_percent = [100, 90, 95]\n"));
  EXPECT_NE(e.find("bad.toml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("decreasing"), std::string::npos) << e;

  e = error_of(write_temp("syntax.toml", "sizes_mm = [60, 40\n"));
  EXPECT_NE(e.find("syntax.toml:"), std::string::npos) << e;
}
