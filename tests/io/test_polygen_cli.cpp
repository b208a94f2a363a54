// polygen generate from the outside: bad input exits with code 2, a one-line
// message naming the value, and no output file; good input writes all outputs.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "fixtures.hpp"
#include "polydem/io/library.hpp"

using namespace polydem;

namespace {

const std::string kPolygen = POLYDEM_BINARY_DIR "/bin/polygen";
const std::string kTable1 = POLYDEM_SOURCE_DIR "/samples/gradation/table1.toml";

struct ToolRun {
  int code = -1;
  std::string err, out;
};

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs polygen with `args` in `dir`; output files go to dir/out.*. `shell`
/// runs first in the same shell (e.g. a ulimit).
ToolRun polygen(const std::filesystem::path& dir, const std::string& args, const std::string& shell = "") {
  const std::string cmd = "cd '" + dir.string() + "' && " + shell + " '" + kPolygen + "' " + args +
                          " > stdout.txt 2> stderr.txt";
  const int status = std::system(cmd.c_str());
  ToolRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = slurp(dir / "stderr.txt");
  r.out = slurp(dir / "stdout.txt");
  std::filesystem::remove(dir / "stderr.txt");
  std::filesystem::remove(dir / "stdout.txt");
  return r;
}

std::vector<std::string> files_in(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

}  // namespace

class PolygenCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(kPolygen)) << kPolygen << " not built";
    dir_ = test::scratch_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// Expects exit code 2, one line on stderr containing `expected`, and no
  /// file other than `inputs` left in the directory.
  void expect_bad(const std::string& args, const std::string& expected, std::vector<std::string> inputs = {}) {
    SCOPED_TRACE(args);
    ToolRun r = polygen(dir_, args + " -o out.polylib --quiet");
    // A warning (--allow-short-classes) may come first.
    while (r.err.rfind("polygen: WARNING: ", 0) == 0) r.err.erase(0, r.err.find('\n') + 1);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    EXPECT_EQ(r.err.rfind("polygen: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    std::sort(inputs.begin(), inputs.end());
    EXPECT_EQ(files_in(dir_), inputs);
    for (const std::string& f : inputs) std::filesystem::remove(dir_ / f);
  }
  std::filesystem::path dir_;
};

TEST_F(PolygenCli, BadGradationFiles) {
  write(dir_ / "nonmono.csv", "60,100\n40,90\n50,95\n");
  expect_bad("generate --gradation nonmono.csv --mass 1", "nonmono.csv:3: sieve size 50 mm after 40 mm", {"nonmono.csv"});
  write(dir_ / "range.csv", "60,100\n40,101\n");
  expect_bad("generate --gradation range.csv --mass 1", "range.csv:2: passing 101 %", {"range.csv"});
  write(dir_ / "neg.csv", "60,100\n-5,10\n");
  expect_bad("generate --gradation neg.csv --mass 1", "neg.csv:2: sieve size -5 mm: expected a positive", {"neg.csv"});
  write(dir_ / "short.toml", "sizes_mm = [60, 10]\npassing_percent = [100]\n");
  expect_bad("generate --gradation short.toml --mass 1", "short.toml:2: 'passing_percent' has 1 values", {"short.toml"});
  expect_bad("generate --gradation missing.csv --mass 1", "missing.csv: cannot open");
}

// docs/reliability.md: a missing .toml was reported as "FILE:0: File could not
// be opened"; a 1e300 mm sieve was accepted and gave a NaN mean volume.
TEST_F(PolygenCli, MissingAndAbsurdGradationFiles) {
  expect_bad("generate --gradation missing.toml --mass 1", "missing.toml: cannot open the gradation file: No such file");
  const ToolRun r = polygen(dir_, "generate --gradation missing.toml --mass 1 -o out.polylib -q");
  EXPECT_EQ(r.err.find(":0:"), std::string::npos) << r.err;
  std::filesystem::create_directory(dir_ / "dir.toml");
  expect_bad("generate --gradation dir.toml --mass 1", "dir.toml: cannot open the gradation file: it is a directory",
             {"dir.toml"});
  write(dir_ / "huge.toml", "sizes_mm = [1e300, 60, 10]\npassing_percent = [100, 50, 0]\n");
  expect_bad("generate --gradation huge.toml --mass 1",
             "huge.toml:1: sieve size 1e+300 mm: expected a size between 0.0001 and 10000 mm", {"huge.toml"});
  write(dir_ / "huge.csv", "20000,100\n60,50\n10,0\n");
  expect_bad("generate --gradation huge.csv --mass 1", "huge.csv:1: sieve size 20000 mm: expected a size between",
             {"huge.csv"});
  write(dir_ / "tiny.csv", "60,100\n10,50\n0.00001,0\n");
  expect_bad("generate --gradation tiny.csv --mass 1", "tiny.csv:3: sieve size 1e-05 mm: expected a size between",
             {"tiny.csv"});
}

// docs/reliability.md: --seed -1 wrapped to 2^64 - 1, --threads -3 ran as all
// cores, --planes 100000 did not name the option.
TEST_F(PolygenCli, SeedThreadsAndPlaneCounts) {
  const std::string g = "generate --allow-short-classes --gradation " + kTable1 + " --mass 1 ";
  expect_bad(g + "--seed -1", "--seed -1: expected a whole number in 0 .. 18446744073709551615");
  expect_bad(g + "--seed 18446744073709551616", "--seed 18446744073709551616: expected a whole number");
  expect_bad(g + "--seed 1.5", "--seed 1.5: expected a whole number");
  expect_bad(g + "--seed abc", "--seed abc: expected a whole number");
  expect_bad(g + "--threads -3", "--threads -3: expected 0 (all cores) or a thread count in 1 .. 4096");
  expect_bad(g + "--threads 100000", "--threads 100000: expected 0 (all cores)");
  expect_bad(g + "--planes 100000", "--planes 100000: expected at most 1000 cutting planes");
  // The largest seed is accepted and reaches the library.
  const ToolRun r = polygen(dir_, "generate --allow-short-classes --gradation " + kTable1 +
                                      " --mass 0.05 --sphere-resolution 1 --seed 18446744073709551615 --no-vtk"
                                      " -o lib.polylib -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_library_file((dir_ / "lib.polylib").string()).parameters.seed, 18446744073709551615ull);
}

TEST_F(PolygenCli, BadOptions) {
  const std::string g = "generate --allow-short-classes --gradation " + kTable1 + " ";
  expect_bad(g + "--mass 1 --min-size 70", "--min-size 70:");
  expect_bad(g + "--mass 1 --min-size 70", "outside the curve");
  expect_bad(g + "--mass 1 --min-size 0.01", "outside the curve");
  expect_bad(g + "--mass 1 --zeta 0.3,1.5", "--zeta 1.5: expected zeta in (0, 1]");
  expect_bad(g + "--mass 1 --zeta 0", "--zeta 0: expected zeta in (0, 1]");
  expect_bad(g + "--mass 1 --planes 0", "--planes 0: expected at least 1 cutting plane");
  expect_bad(g + "--mass -2", "--mass -2: target mass -2 kg: expected a positive mass");
  expect_bad(g + "--box 0.3x0.3x0.2 --porosity 1", "--porosity 1: expected a value in [0, 1)");
  expect_bad(g + "--box 0.3x0.3x0.2 --porosity -0.1", "--porosity -0.1");
  expect_bad(g + "--box 0.3x0.3x0.2 --void-ratio -1", "void ratio -1: expected a value >= 0");
  expect_bad(g + "--box 0.3x0.3 --void-ratio 0.35", "--box 0.3x0.3");
  expect_bad(g + "--box 0.3x0.3x0.2", "exactly one of --porosity or --void-ratio");
  expect_bad(g, "exactly one of --mass");
  expect_bad(g + "--mass 1 --correction magic", "--correction magic");
  expect_bad(g + "--mass 1 --size-by volume", "--size-by volume");
  expect_bad(g + "--mass 1 --l-min 1.2", "--l-min 1.2");
  expect_bad(g + "--mass 1 --density 0", "--density 0");
  expect_bad(g + "--mass 1 --planes abc", "--planes");
  expect_bad(g + "--mass 1 --representation clump --clump-spheres 0", "--clump-spheres 0");
  expect_bad(g + "--mass 1 --correction paper --planes 4 --l-min 0.4", "expected P <= 0.9");
  expect_bad(g + "--mass 1 --fines scale --scale-from 80", "scale-from size 80 mm is outside the curve");
}

// Issue 11: --mass 1e9 was killed by the kernel at 21 GB. Now refused before
// anything is drawn, naming the estimate, the limit and how to raise it.
TEST_F(PolygenCli, RefusesWhatCannotFit) {
  const std::string g = "generate --allow-short-classes --gradation " + kTable1 + " ";
  expect_bad(g + "--mass 1e9", "--mass 1e+09: about 1.4");
  expect_bad(g + "--mass 1e9", "GB of physical memory; --max-memory GB raises it");
  // ~2800 candidates of ~31 kB each (measured) exceed 50 MB.
  expect_bad(g + "--mass 20 --max-memory 0.05", "GB of memory, more than the limit of 0.05 GB (--max-memory)");
  expect_bad(g + "--mass 1 --max-memory 0", "--max-memory 0: expected a positive size in GB");
  // With the memory limit lifted the count is still refused (32-bit ids).
  expect_bad(g + "--mass 1e9 --max-memory 1e12", "a library can hold (32-bit particle ids)");
}

TEST_F(PolygenCli, MissingOutputDirectory) {
  const ToolRun r = polygen(dir_, "generate --allow-short-classes --gradation " + kTable1 + " --mass 1 -o nodir/out.polylib --quiet");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("nodir"), std::string::npos) << r.err;
  EXPECT_TRUE(files_in(dir_).empty());
}

TEST_F(PolygenCli, HelpListsOptionsWithDefaults) {
  const ToolRun r = polygen(dir_, "generate --help");
  EXPECT_EQ(r.code, 0);
  for (const char* s : {"--gradation", "--min-size", "[mm]", "--fines", "--box", "--void-ratio", "--porosity", "--mass",
                        "--density", "2650", "--planes", "--zeta", "--l-min", "--normals", "--sphere-resolution",
                        "--size-by", "--correction", "--representation", "--clump-spheres", "--seed", "--quiet"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

TEST_F(PolygenCli, WritesAllOutputs) {
  const ToolRun r = polygen(dir_, "generate --allow-short-classes --gradation " + kTable1 +
                                  " --box 0.06x0.06x0.06 --void-ratio 0.35 --min-size 10 --sphere-resolution 1 "
                                  "-o out.polylib --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(files_in(dir_), (std::vector<std::string>{"out.polylib", "out.report.csv", "out.report.svg", "out.vtp"}));
  EXPECT_NE(r.out.find("scalp: 52 %"), std::string::npos) << r.out;
  const ParticleLibrary lib = read_library_file((dir_ / "out.polylib").string());
  EXPECT_GT(lib.particles.size(), 5u);
  EXPECT_EQ(lib.parameters.seed, 1u);
  EXPECT_EQ(lib.parameters.correction, Correction::exact);
  EXPECT_EQ(lib.parameters.size_by, SizeBy::sieve);
  // V_s = 0.000216 / 1.35 m^3 at 2650 kg/m^3.
  EXPECT_NEAR(lib.parameters.target_mass, 0.000216 / 1.35 * 2650, 1e-12);
}

TEST_F(PolygenCli, OptionsReachTheLibrary) {
  const ToolRun r = polygen(dir_, "generate --allow-short-classes --gradation " + kTable1 +
                                      " --mass 0.15 --min-size 5 --fines scale --scale-from 5 --l-min 0.4 --planes 4"
                                      " --normals uniform --sphere fibonacci --sphere-resolution 60 --sphere-fit"
                                      " equal-volume --size-by sphere --correction none --within-class mass-log"
                                      " --representation clump --clump-spheres 3 --seed 9 --density 2000 --no-vtk"
                                      " --report rep -o lib.polylib --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(files_in(dir_), (std::vector<std::string>{"lib.polylib", "rep.csv", "rep.svg"}));
  EXPECT_NE(r.out.find("scale: all sizes divided by k = 1"), std::string::npos) << r.out;
  const ParticleLibrary lib = read_library_file((dir_ / "lib.polylib").string());
  const LibraryParameters& p = lib.parameters;
  EXPECT_EQ(lib.representation, Representation::clump);
  EXPECT_EQ(p.fines, FineTreatment::scale);
  EXPECT_DOUBLE_EQ(p.size_divisor, 1.0);  // 5 mm maps to d_min = 5 mm
  EXPECT_DOUBLE_EQ(p.min_size, 0.005);
  EXPECT_TRUE(p.zeta_set.empty());
  EXPECT_DOUBLE_EQ(p.l_min, 0.4);
  EXPECT_EQ(p.plane_count, 4);
  EXPECT_EQ(p.normals, NormalScheme::uniform);
  EXPECT_EQ(p.tessellation, SphereTessellation::fibonacci);
  EXPECT_EQ(p.resolution, 60);
  EXPECT_EQ(p.fit, SphereFit::equal_volume);
  EXPECT_EQ(p.size_by, SizeBy::sphere);
  EXPECT_EQ(p.correction, Correction::none);
  EXPECT_EQ(p.within_class, WithinClass::mass_log);
  EXPECT_EQ(p.clump_spheres, 3);
  EXPECT_EQ(p.seed, 9u);
  EXPECT_DOUBLE_EQ(p.density, 2000);
  ASSERT_FALSE(lib.particles.empty());
  for (const LibraryParticle& q : lib.particles) {
    EXPECT_EQ(q.planes.size(), 4u);
    for (const CuttingPlane& c : q.planes) EXPECT_GE(c.zeta, 0.4);
    EXPECT_LE(q.clump.size(), 3u);
    EXPECT_DOUBLE_EQ(q.mass, 2000 * q.volume);
  }
  // Classes between 5 mm and 60 mm: the 6 sieves 60 .. 5 mm.
  ASSERT_EQ(lib.classes.size(), 5u);
  EXPECT_DOUBLE_EQ(lib.classes.back().lower, 0.005);
}

// -o NAME.polylib.cbor writes CBOR; convert goes both ways, refuses to replace
// an existing output without --force, and JSON -> CBOR -> JSON is byte-identical.
TEST_F(PolygenCli, CborOutputAndConvert) {
  ToolRun r = polygen(dir_, "generate --allow-short-classes --gradation " + kTable1 +
                                " --mass 0.3 --min-size 20 --sphere-resolution 0 -o lib.polylib.cbor -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(files_in(dir_), (std::vector<std::string>{"lib.polylib.cbor", "lib.report.csv", "lib.report.svg", "lib.vtp"}));
  const std::string cbor = slurp(dir_ / "lib.polylib.cbor");
  ASSERT_FALSE(cbor.empty());
  EXPECT_NE(cbor[0], '{');
  const ParticleLibrary lib = read_library_file((dir_ / "lib.polylib.cbor").string());
  EXPECT_GT(lib.particles.size(), 2u);
  r = polygen(dir_, "convert lib.polylib.cbor lib.polylib");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(dir_ / "lib.polylib")[0], '{');
  r = polygen(dir_, "convert lib.polylib again.cbor");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(dir_ / "again.cbor"), cbor);
  r = polygen(dir_, "convert lib.polylib again.cbor");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("again.cbor: exists; expected a new file name (--force replaces it)"), std::string::npos) << r.err;
  r = polygen(dir_, "convert --force lib.polylib again.cbor");
  EXPECT_EQ(r.code, 0) << r.err;
  r = polygen(dir_, "convert missing.polylib x.cbor");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.polylib: cannot open the library file"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "x.cbor"));
}

namespace {

/// Each file's bytes and inode: a file replaced by a rename has a new inode
/// even when its bytes are the same.
struct FileState {
  std::string bytes;
  ino_t inode = 0;
  bool operator==(const FileState&) const = default;
};

std::map<std::string, FileState> snapshot(const std::filesystem::path& dir) {
  std::map<std::string, FileState> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    struct stat st {};
    if (!e.is_regular_file() || ::stat(e.path().c_str(), &st) != 0) continue;
    out[e.path().filename().string()] = {slurp(e.path()), st.st_ino};
  }
  return out;
}

const std::string kSmall = "--allow-short-classes --gradation " + kTable1 + " --mass 0.05 --sphere-resolution 0 -q";
// A file size limit (RLIMIT_FSIZE, a stand-in for a full disk: writes past it
// fail with EFBIG) well below the library's ~18 kB, with SIGXFSZ ignored so
// that the write fails instead of killing the process. dash counts 512-byte
// blocks, bash 1024: 4 or 8 kB.
const std::string kFileLimit = "ulimit -f 8 && trap '' XFSZ &&";

}  // namespace

// Issue 11: an existing output is never silently replaced.
TEST_F(PolygenCli, RefusesToReplaceOutputsWithoutForce) {
  ASSERT_EQ(polygen(dir_, "generate " + kSmall + " -o out.polylib").code, 0);
  const auto before = snapshot(dir_);
  ASSERT_EQ(before.size(), 4u);
  ToolRun r = polygen(dir_, "generate " + kSmall + " -o out.polylib");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("out.polylib: exists; expected a new file name (--force replaces it)"), std::string::npos) << r.err;
  EXPECT_EQ(snapshot(dir_), before);
  // Any one of the four outputs is enough to refuse.
  std::filesystem::remove(dir_ / "out.polylib");
  r = polygen(dir_, "generate " + kSmall + " -o out.polylib");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("out.report.csv: exists"), std::string::npos) << r.err;
  r = polygen(dir_, "generate " + kSmall + " -o out.polylib --force");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto after = snapshot(dir_);
  ASSERT_EQ(after.size(), 4u);
  // Same seed, same bytes, but the files still there were replaced (new
  // inodes; the removed library's inode may be reused).
  for (const auto& [name, state] : after) {
    EXPECT_EQ(state.bytes, before.at(name).bytes) << name;
    if (name != "out.polylib") EXPECT_NE(state.inode, before.at(name).inode) << name;
  }
}

// Issue 11: a write that fails (here a file size limit) exits non-zero naming
// the file, leaves every earlier output as it was (same inode, same bytes)
// and no temporary file; generate and convert.
TEST_F(PolygenCli, FailedWriteLeavesEarlierOutputs) {
  ASSERT_EQ(polygen(dir_, "generate " + kSmall + " -o out.polylib").code, 0);
  ASSERT_EQ(polygen(dir_, "convert out.polylib conv.polylib.cbor").code, 0);
  const auto before = snapshot(dir_);
  ASSERT_EQ(before.size(), 5u);
  ASSERT_GT(before.at("out.polylib").bytes.size(), 12000u);  // over the limit (both shells)
  ToolRun r = polygen(dir_, "generate " + kSmall + " -o out.polylib --force", kFileLimit);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("polygen: failed: cannot write 'out.polylib': File too large"), std::string::npos) << r.err;
  EXPECT_EQ(snapshot(dir_), before);
  r = polygen(dir_, "convert --force out.polylib conv.polylib.cbor", kFileLimit);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("cannot write 'conv.polylib.cbor': File too large"), std::string::npos) << r.err;
  EXPECT_EQ(snapshot(dir_), before);
  // The same commands without the limit do replace the files (the test can fail).
  ASSERT_EQ(polygen(dir_, "convert --force out.polylib conv.polylib.cbor").code, 0);
  EXPECT_NE(snapshot(dir_).at("conv.polylib.cbor").inode, before.at("conv.polylib.cbor").inode);
}

// Unwritable places: a "directory" that is a regular file (ENOTDIR), /proc and
// /sys (no new files even for root). Refused before any work (exit 2).
TEST_F(PolygenCli, UnwritableOutputDirectories) {
  write(dir_ / "plain", "x");
  for (const std::string& out : {std::string("plain/out.polylib"), std::string("/proc/out.polylib"),
                                 std::string("/sys/out.polylib")}) {
    SCOPED_TRACE(out);
    const ToolRun r = polygen(dir_, "generate " + kSmall + " -o " + out);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("output '" + out + "': cannot create a file in directory"), std::string::npos) << r.err;
    EXPECT_EQ(files_in(dir_), std::vector<std::string>{"plain"});
  }
  const ToolRun r = polygen(dir_, "generate " + kSmall + " -o plain/out.polylib");
  EXPECT_NE(r.err.find("Not a directory"), std::string::npos) << r.err;
}

// A real full disk: a small tmpfs holding an earlier library, filled until the
// new library's temporary file fits but the next output does not. Nothing is
// replaced (all outputs are written before any is renamed), no temporary file
// stays. Needs mount (root or CAP_SYS_ADMIN); skipped where not permitted.
TEST_F(PolygenCli, FullDiskLeavesEarlierOutputs) {
  const std::filesystem::path mnt = dir_ / "mnt";
  std::filesystem::create_directory(mnt);
  if (std::system(("mount -t tmpfs -o size=1m tmpfs '" + mnt.string() + "' 2> /dev/null").c_str()) != 0)
    GTEST_SKIP() << "mount -t tmpfs is not permitted here (needs root or CAP_SYS_ADMIN)";
  struct Unmount {
    std::string dir;
    ~Unmount() { (void)std::system(("umount '" + dir + "'").c_str()); }
  } unmount{mnt.string()};
  ASSERT_EQ(polygen(dir_, "generate " + kSmall + " -o mnt/out.polylib").code, 0);
  const auto before = snapshot(mnt);
  ASSERT_EQ(before.size(), 4u);
  // Leave room for the library (rounded up to 4 kB pages) and 4 kB more: the
  // report .csv fits, the .svg (6 kB) does not.
  struct statvfs fs {};
  ASSERT_EQ(::statvfs(mnt.c_str(), &fs), 0);
  const std::size_t page = 4096, lib = before.at("out.polylib").bytes.size();
  const std::size_t room = (lib + page - 1) / page * page + page;
  const std::size_t free = static_cast<std::size_t>(fs.f_bavail) * fs.f_frsize;
  ASSERT_GT(free, room);
  {
    std::ofstream fill(mnt / "fill", std::ios::binary);
    fill << std::string(free - room, 'x');
  }
  ToolRun r = polygen(dir_, "generate " + kSmall + " -o mnt/out.polylib --force");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("'mnt/out.polylib'"), std::string::npos) << "the library should have fit: " << r.err;
  EXPECT_NE(r.err.find("cannot write 'mnt/out."), std::string::npos) << r.err;
  auto after = snapshot(mnt);
  after.erase("fill");
  EXPECT_EQ(after, before);
  // With room again, --force replaces them.
  std::filesystem::remove(mnt / "fill");
  r = polygen(dir_, "generate " + kSmall + " -o mnt/out.polylib --force");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(snapshot(mnt).at("out.polylib").inode, before.at("out.polylib").inode);
}

// docs/reliability.md: sizes [200, 60, ...] mm passing [100, 50, ...] % with
// --mass 1 gave exit 0 and a library 57 % short: the 200-60 mm class's 0.5 kg
// cannot hold one particle. Refused, naming the class, its share, one
// particle's mass (rho pi E[d^3] / 6 for log-uniform sizes, computed here) and
// the smallest amount that holds one; --allow-short-classes accepts it loudly.
TEST_F(PolygenCli, AmountTooSmallForAClass) {
  write(dir_ / "big.toml", "sizes_mm = [200, 60, 50, 40, 30, 20, 10]\npassing_percent = [100, 50, 40, 30, 15, 5, 0]\n");
  const double a = 0.06 * 1.001, b = 0.2 * 0.999;  // the class margin
  const double one = 2650 * M_PI / 6 * (b * b * b - a * a * a) / (3 * std::log(b / a));  // 2.99 kg
  std::ostringstream os;
  os.precision(3);
  os << "class 200-60 mm: its share of --mass 1 is 0.5 kg, less than one particle of the class (" << one
     << " kg on average, " << 2650 * M_PI / 6 * a * a * a << " kg at 60 mm, at 2650 kg/m^3) (2 more class(es) too)"
     << ": the library would miss up to 50 % of its mass; --mass " << std::ceil(one / 0.5 * 100) / 100
     << " or more holds one (--allow-short-classes accepts the shortfall)";
  expect_bad("generate --gradation big.toml --mass 1", os.str(), {"big.toml"});
  write(dir_ / "big.toml", "sizes_mm = [200, 60, 50, 40, 30, 20, 10]\npassing_percent = [100, 50, 40, 30, 15, 5, 0]\n");
  // The suggested amount passes the check, a little less does not.
  const std::string at = "generate --gradation big.toml --no-vtk -q -o ok.polylib --sphere-resolution 0 --mass ";
  const double needed = std::ceil(one / 0.5 * 100) / 100;
  ToolRun r = polygen(dir_, at + std::to_string(needed - 0.02));
  EXPECT_EQ(r.code, 2) << r.err;
  r = polygen(dir_, at + std::to_string(needed));
  EXPECT_EQ(r.code, 0) << r.err;
  // A box: its sides scaled by the cube root of the same factor.
  r = polygen(dir_, "generate --gradation " + kTable1 + " --box 0.05x0.05x0.05 --void-ratio 0.35 -o box.polylib -q");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("class 60-50 mm: its share of --box 0.05x0.05x0.05 is 0.0256 kg"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--box 0.105x0.105x0.105 or larger holds one"), std::string::npos) << r.err;
  // Accepted with the option: a warning on stderr, exit 0, the library short.
  r = polygen(dir_, "generate --gradation big.toml --mass 1 --allow-short-classes --no-vtk -q -o short.polylib");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.rfind("polygen: WARNING: class 200-60 mm: its share of --mass 1 is 0.5 kg", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("(accepted: --allow-short-classes)"), std::string::npos) << r.err;
  const ParticleLibrary lib = read_library_file((dir_ / "short.polylib").string());
  EXPECT_EQ(lib.classes.front().count, 0u);
}
