// The trade study's bookkeeping through a launcher that runs nothing
// (scenes/trade_study.hpp): each run is its library step then its shear step,
// the reference runs once for every knob, at most `jobs` steps are out at a
// time, a failed step is the run's failure, and finished runs are reused
// until what describes them changes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "polydem/scenes/trade_study.hpp"
#include "shear_fixtures.hpp"

using namespace polydem;
namespace fs = std::filesystem;

namespace {

class FakeLauncher : public StudyLauncher {
 public:
  std::string describe(const TradeStudySpec&, const StudyStep& step) const override {
    std::string s = step.kind == StudyStep::Kind::library ? "library" : "shear";
    s += " seed " + std::to_string(step.seed);
    for (const auto& [k, v] : step.options.scene) s += " " + k + "=" + v;
    return s + "\n";
  }
  std::size_t start(const TradeStudySpec&, const StudyStep& step) override {
    out_.push_back(step);
    max_out = std::max(max_out, out_.size());
    started.push_back(step);
    return ++tickets_;  // steps end in the order started: the oldest out has ticket first_ + 1
  }
  StudyStepEnd wait_any() override {
    EXPECT_FALSE(out_.empty());
    const StudyStep step = out_.front();
    out_.erase(out_.begin());
    StudyStepEnd e;
    e.ticket = ++first_;
    e.wall_s = 1;
    if (step.kind == StudyStep::Kind::library) {
      std::ofstream(step.library) << "library";
      e.succeeded = fs::exists(step.library);
      e.how = "fake polygen exit 0";
    } else if (step.options.scene.count("fail.me")) {
      e.how = "fake polyshear exit 1";
    } else {
      EXPECT_TRUE(fs::exists(step.library)) << "the shear step ran before its library";
      fs::create_directories(step.run_dir);
      std::ofstream(fs::path(step.run_dir) / "summary.json") << "{}";  // finished, figures unreadable
      e.succeeded = true;
      e.how = "fake polyshear exit 0";
    }
    return e;
  }
  std::vector<StudyStep> started;
  std::size_t max_out = 0;

 private:
  std::vector<StudyStep> out_;
  std::size_t tickets_ = 0, first_ = 0;
};

TradeStudySpec two_knobs() {
  TradeStudySpec s;
  s.source = "fake study";
  s.title = "fake";
  s.seeds = {1, 2};
  const auto knob = [](const std::string& name, const std::string& label, const std::string& key) {
    StudyKnob k;
    k.name = name;
    k.finest = "ref";
    StudySetting ref;
    ref.label = "ref";
    ref.reference = true;
    StudySetting other;
    other.label = label;
    other.options.scene[key] = "1";
    k.settings = {ref, other};
    return k;
  };
  s.knobs = {knob("k1", "a", "x.y"), knob("k2", "b", "fail.me")};
  return s;
}

}  // namespace

TEST(TradeStudy, RunsEachStepThroughTheLauncherAndReusesFinishedRuns) {
  TradeStudySpec spec = two_knobs();
  TradeStudyOptions opt;
  opt.out_dir = test::temp_path("trade_study");
  opt.jobs = 2;
  opt.progress = false;
  fs::remove_all(opt.out_dir);

  FakeLauncher first;
  const TradeStudyResult r = run_trade_study(spec, opt, first);
  // Reference (shared), a, b: three settings by two seeds, two steps each.
  ASSERT_EQ(r.runs.size(), 6u);
  EXPECT_EQ(first.started.size(), 12u);
  EXPECT_LE(first.max_out, 2u);
  std::set<std::string> libraries;
  for (const StudyStep& s : first.started)
    if (s.kind == StudyStep::Kind::library) EXPECT_TRUE(libraries.insert(s.library).second) << s.library;
  EXPECT_EQ(libraries.size(), 6u);
  for (const StudyRun& run : r.runs) {
    EXPECT_FALSE(run.ok);
    if (run.label == "b")
      EXPECT_EQ(run.failure, "fake polyshear exit 1 (" + (fs::path(run.dir) / "log.txt").string() + ")");
    else
      EXPECT_NE(run.failure.find("unreadable"), std::string::npos) << run.failure;
  }
  ASSERT_EQ(r.rows.size(), 4u);  // the reference row appears under each knob
  for (const char* f : {"tradeoff.md", "tradeoff.csv", "runs.csv", "tradeoff_k1.svg", "tradeoff_k2.svg"})
    EXPECT_TRUE(fs::exists(fs::path(opt.out_dir) / f)) << f;

  // Again: only b's runs, which left no summary, run again.
  FakeLauncher second;
  run_trade_study(spec, opt, second);
  EXPECT_EQ(second.started.size(), 4u);
  for (const StudyStep& s : second.started) EXPECT_EQ(s.options.scene.count("fail.me"), 1u);

  // A setting whose description changes runs again; the reference does not.
  spec.knobs[0].settings[1].options.scene["x.y"] = "2";
  FakeLauncher third;
  run_trade_study(spec, opt, third);
  EXPECT_EQ(third.started.size(), 8u);
  for (const StudyStep& s : third.started) EXPECT_EQ(s.options.scene.size(), 1u) << "the reference ran again";
  fs::remove_all(opt.out_dir);
}
