// polygen across processes: the same seed gives byte-identical outputs (the
// library, the .vtp and the report), whatever the --threads count; another
// seed gives another library.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "fixtures.hpp"

namespace {

const std::string kPolygen = POLYDEM_BINARY_DIR "/bin/polygen";
const std::string kTable1 = POLYDEM_SOURCE_DIR "/samples/gradation/table1.toml";
const char* const kOutputs[] = {"lib.polylib", "lib.vtp", "lib.report.csv", "lib.report.svg"};

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// One polygen process in its own directory `root/tag`; returns the directory.
std::filesystem::path run(const std::filesystem::path& root, const std::string& tag, int seed, int threads) {
  const auto dir = root / tag;
  std::filesystem::create_directories(dir);
  const std::string cmd = "cd '" + dir.string() + "' && '" + kPolygen + "' generate --allow-short-classes --gradation '" + kTable1 +
                          "' --mass 1.5 --seed " + std::to_string(seed) + " --threads " + std::to_string(threads) +
                          " -q -o lib.polylib > stdout.txt 2> stderr.txt";
  const int status = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd << "\n" << slurp(dir / "stderr.txt");
  return dir;
}

}  // namespace

TEST(PolygenReproducible, SameSeedSameBytesAcrossProcessesAndThreadCounts) {
  ASSERT_TRUE(std::filesystem::exists(kPolygen)) << kPolygen << " not built";
  const auto root = polydem::test::scratch_dir("reproducible");
  const auto first = run(root, "t1_a", 1, 1);
  std::vector<std::string> reference;
  for (const char* name : kOutputs) {
    reference.push_back(slurp(first / name));
    ASSERT_FALSE(reference.back().empty()) << name;
  }
  ASSERT_NE(reference[0].find("\"particles\""), std::string::npos);
  // Same thread count again, then 2 and 3 workers (3 > cores on small machines).
  for (auto [tag, threads] : {std::pair{"t1_b", 1}, std::pair{"t2", 2}, std::pair{"t3", 3}}) {
    const auto dir = run(root, tag, 1, threads);
    for (std::size_t i = 0; i < std::size(kOutputs); ++i)
      EXPECT_TRUE(slurp(dir / kOutputs[i]) == reference[i]) << kOutputs[i] << " differs with --threads " << threads;
  }
  const auto other = run(root, "seed2", 2, 2);
  EXPECT_FALSE(slurp(other / "lib.polylib") == reference[0]) << "--seed 2 gave the library of --seed 1";
  std::filesystem::remove_all(root);
}
