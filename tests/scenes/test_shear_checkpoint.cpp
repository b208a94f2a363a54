// A normal stress's run stopped, saved to a file, loaded and continued, at
// several moments (loading and shearing), ends bitwise where the run that
// never stopped ends; damaged checkpoints are refused with the file named.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "polydem/io/checkpoint.hpp"
#include "polydem/scenes/shear_checkpoint.hpp"
#include "shear_fixtures.hpp"

using namespace polydem;
namespace fs = std::filesystem;

namespace {

/// The tiny scene on one thread, a short loading and shear (1 stress).
ShearTestSpec spec() {
  ShearTestSpec s = test::tiny_spec("", {100});
  s.source = "checkpoint test";
  s.max_shear_displacement = 0.002;
  s.growth_steps = 1000;
  s.max_settle_steps = 40000;
  s.settle_unbalanced_ratio = 0.05;
  // Loading judged on the plate stress alone (the other criteria would
  // outlast the stops): the test is about resuming, in both stages.
  s.loading_velocity_fraction = 1e9;
  s.loading_horizontal_fraction = 1e9;
  s.max_loading_steps = 20000;
  s.threads = 1;
  return s;
}

std::string temp(const std::string& tag) { return test::temp_path("ckpt_" + tag); }

}  // namespace

TEST(ShearCheckpoint, StopSaveLoadContinueIsBitwiseTheSame) {
  const ShearTestSpec sp = spec();
  PreparedSample sample = prepare_sample(sp, test::tiny_library(Representation::sphere), {});
  // The prepared sample itself through a file.
  const std::string prepared = temp("prepared");
  save_prepared_sample(sample, prepared);
  const PreparedSample back = load_prepared_sample(prepared);
  EXPECT_EQ(back.world.save(), sample.world.save());
  EXPECT_EQ(back.height, sample.height);
  fs::remove(prepared);

  StressRun straight = start_normal_stress(sp, sample, 100);
  ASSERT_TRUE(continue_normal_stress(sp, sample, straight, {}, {}));

  // Stop after 37, then 60, 150 ... more servo updates (in loading and in
  // shearing), each time through a checkpoint file.
  StressRun run = start_normal_stress(sp, sample, 100);
  const std::string path = temp("run");
  int calls = 0, stops = 0;
  std::vector<int> at{37, 60, 150, 250, 400, 300, 100, 100};
  bool saw_load = false, saw_shear = false;
  while (!continue_normal_stress(sp, sample, run, {}, [&] {
    ++calls;
    return stops < static_cast<int>(at.size()) && calls == at[stops];
  })) {
    ++stops;
    saw_load |= run.stage == StressRun::Stage::load;
    saw_shear |= run.stage == StressRun::Stage::shear;
    save_stress_run(run, path);
    run = load_stress_run(path);
    calls = 0;
  }
  fs::remove(path);
  EXPECT_GE(stops, 3);
  EXPECT_TRUE(saw_load && saw_shear) << "stops should fall in both stages";
  ASSERT_EQ(run.result.series.size(), straight.result.series.size());
  ASSERT_GT(run.result.series.size(), 5u);
  EXPECT_EQ(std::memcmp(run.result.series.data(), straight.result.series.data(),
                        run.result.series.size() * sizeof(ShearRecord)),
            0);
  ASSERT_EQ(run.world.body_count(), straight.world.body_count());
  for (std::uint32_t i = 0; i < run.world.body_count(); ++i) {
    EXPECT_EQ(run.world.position(i), straight.world.position(i)) << i;
    EXPECT_EQ(run.world.orientation(i), straight.world.orientation(i)) << i;
    EXPECT_EQ(run.world.velocity(i), straight.world.velocity(i)) << i;
    EXPECT_EQ(run.world.angular_momentum(i), straight.world.angular_momentum(i)) << i;
  }
  EXPECT_EQ(run.world.step_count(), straight.world.step_count());
  EXPECT_EQ(run.result.loading_steps, straight.result.loading_steps);
}

TEST(ShearCheckpoint, DamagedFilesAreRefusedNamingTheFile) {
  const std::string path = temp("damaged");
  ByteWriter w;
  w.put(1.5);
  w.put_string("payload");
  write_checkpoint(path, "shear-stress-run", 1, w.bytes());
  EXPECT_NO_THROW(read_checkpoint(path, "shear-stress-run", 1));
  auto expect_error = [&](const std::string& what) {
    try {
      read_checkpoint(path, "shear-stress-run", 1);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  EXPECT_THROW(read_checkpoint(path, "prepared-sample", 1), CheckpointError);
  EXPECT_THROW(read_checkpoint(path, "shear-stress-run", 2), CheckpointError);
  // Flip one payload byte: the checksum catches it.
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(-3, std::ios::end);
    char c;
    f.read(&c, 1);
    f.seekp(-3, std::ios::end);
    c ^= 0x10;
    f.write(&c, 1);
  }
  expect_error("flipped byte");
  // Truncate it.
  fs::resize_file(path, fs::file_size(path) - 5);
  expect_error("truncated");
  fs::resize_file(path, 3);
  expect_error("3 bytes");
  fs::remove(path);
  EXPECT_THROW(read_checkpoint(path, "shear-stress-run", 1), CheckpointError);
}
