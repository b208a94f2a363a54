// Report CSV/SVG, VTK file and atomic output.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "fixtures.hpp"
#include "polydem/io/atomic_file.hpp"
#include "polydem/io/gradation_report.hpp"
#include "polydem/io/vtk_library.hpp"

using namespace polydem;

namespace {

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(Report, CsvRowsMatchTheReport) {
  const GeneratedLibrary& g = test::cached_library(Representation::polyhedron);
  std::ostringstream os;
  write_report_csv(g.report, os);
  const auto rows = parse_csv(os.str());
  const std::size_t nc = g.report.classes.size();
  ASSERT_EQ(rows.size(), nc + 3);  // header, classes, finer, total
  const auto& h = rows[0];
  auto col = [&](const std::string& name) {
    const auto it = std::find(h.begin(), h.end(), name);
    EXPECT_NE(it, h.end()) << name;
    return static_cast<std::size_t>(it - h.begin());
  };
  double sum_exact = 0, sum_target = 0;
  for (std::size_t c = 0; c < nc; ++c) {
    const auto& r = rows[c + 1];
    ASSERT_EQ(r.size(), h.size());
    EXPECT_NEAR(std::stod(r[col("upper_mm")]), g.report.classes[c].upper * 1e3, 1e-9);
    EXPECT_NEAR(std::stod(r[col("target_kg")]), g.report.target_mass[c], 1e-9 * g.report.target_mass[c]);
    EXPECT_EQ(std::stoul(r[col("exact_count")]), g.report.modes[2].count[c]);
    EXPECT_NEAR(std::stod(r[col("exact_kg")]), g.report.modes[2].mass[c], 1e-9 * g.report.target_mass[c]);
    EXPECT_NEAR(std::stod(r[col("paper_kg")]), g.report.modes[1].mass[c], 1e-9 * g.report.target_mass[c]);
    EXPECT_NEAR(std::stod(r[col("none_error_pct")]),
                100 * (g.report.modes[0].mass[c] / g.report.target_mass[c] - 1), 1e-4);
    sum_exact += std::stod(r[col("exact_kg")]);
    sum_target += std::stod(r[col("target_kg")]);
  }
  const auto& total = rows.back();
  EXPECT_EQ(total[0], "total");
  EXPECT_NEAR(std::stod(total[col("exact_kg")]), sum_exact, 1e-9);
  EXPECT_NEAR(std::stod(total[col("target_kg")]), sum_target, 1e-9);
  EXPECT_NEAR(sum_target, g.report.total_target, 1e-9);
}

TEST(Report, SvgHasAllCurves) {
  std::ostringstream os;
  write_report_svg(test::cached_library(Representation::polyhedron).report, os);
  const std::string svg = os.str();
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  std::size_t polylines = 0;
  for (std::size_t p = svg.find("<polyline"); p != std::string::npos; p = svg.find("<polyline", p + 1)) ++polylines;
  EXPECT_EQ(polylines, 5u);  // target, none, paper, exact, re-sieved
  for (const char* label : {"target", "achieved, none", "achieved, paper", "achieved, exact (library)", "log scale"})
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  EXPECT_EQ(svg.find("nan"), std::string::npos);
}

TEST(VtkFile, CellsAndArrays) {
  for (Representation rep : {Representation::polyhedron, Representation::sphere, Representation::clump}) {
    const ParticleLibrary& lib = test::cached_library(rep).library;
    const auto dir = test::scratch_dir("vtk");
    const auto path = dir / "lib.vtp";
    write_library_vtp(lib, path.string());
    const std::string text = slurp(path);
    ASSERT_FALSE(text.empty());
    EXPECT_NE(text.find("<VTKFile"), std::string::npos);
    for (const char* name : {"particle_id", "size_class", "volume", "sieve_size", "part"})
      EXPECT_NE(text.find("Name=\"" + std::string(name) + "\""), std::string::npos) << name;
    std::size_t faces = 0;
    for (const LibraryParticle& p : lib.particles) {
      faces += rep == Representation::sphere ? 320 : p.shape.face_count();
      if (rep == Representation::clump) faces += 320 * p.clump.size();
    }
    EXPECT_NE(text.find("NumberOfPolys=\"" + std::to_string(faces) + "\""), std::string::npos) << to_string(rep);
    int files = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
    EXPECT_EQ(files, 1);
    std::filesystem::remove_all(dir);
  }
}

TEST(AtomicFile, CommitOrNothing) {
  const auto dir = test::scratch_dir("atomic");
  {
    AtomicFile f(dir / "a.txt");
    f.stream() << "hello";
    EXPECT_FALSE(std::filesystem::exists(dir / "a.txt"));
  }  // not committed: removed
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  {
    AtomicFile f(dir / "b.txt");
    f.stream() << "hello";
    f.commit();
  }
  EXPECT_EQ(slurp(dir / "b.txt"), "hello");
  {
    AtomicFile f(dir / "b.txt");  // replaces only on commit
    f.stream() << "other";
  }
  EXPECT_EQ(slurp(dir / "b.txt"), "hello");
  EXPECT_THROW(AtomicFile(dir / "missing" / "c.txt"), std::invalid_argument);
  std::filesystem::remove_all(dir);
}

TEST(AtomicFileSet, OneFailedWriteReplacesNone) {
  const auto dir = test::scratch_dir("atomic_set");
  for (const char* name : {"a.txt", "b.txt"}) {
    AtomicFile f(dir / name);
    f.stream() << "old " << name;
    f.commit();
  }
  {
    AtomicFileSet files;
    files.add(dir / "a.txt").stream() << "new a";
    AtomicFile& b = files.add(dir / "b.txt");
    b.stream() << "new b";
    b.stream().setstate(std::ios::badbit);  // a write that failed (as on a full disk)
    files.add(dir / "c.txt").stream() << "new c";
    try {
      files.commit();
      FAIL() << "a failed write was committed";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("b.txt"), std::string::npos) << e.what();
    }
    EXPECT_EQ(slurp(dir / "a.txt"), "old a.txt") << "replaced before every file was written";
    EXPECT_EQ(slurp(dir / "b.txt"), "old b.txt");
  }
  // Nothing else is left: no c.txt, no temporary file.
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 2);
  // All written: all replaced, also a file written by another writer to its
  // temporary path.
  AtomicFileSet files_ok;
  files_ok.add(dir / "a.txt").stream() << "new a";
  {
    AtomicFile& b = files_ok.add(dir / "b.txt");
    std::ofstream(b.temp_path()) << "new b";
  }
  files_ok.commit();
  EXPECT_EQ(files_ok.size(), 0u);
  EXPECT_EQ(slurp(dir / "a.txt"), "new a");
  EXPECT_EQ(slurp(dir / "b.txt"), "new b");
  std::filesystem::remove_all(dir);
}
