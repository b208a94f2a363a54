#pragma once
// The trade study's launcher for `polyshear study`: each step of a run is a
// child process, polygen generate (the library) or polyshear (the shear test),
// so that its wall time, CPU time and peak resident memory are its own
// (wait4). The study itself (scenes/trade_study.hpp) starts no program.
#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "polydem/scenes/trade_study.hpp"

namespace polydem::cli {

class ProcessLauncher : public StudyLauncher {
 public:
  /// Runs polygen and polyshear from `bin_dir`. Throws std::runtime_error
  /// naming the file when either is not there.
  explicit ProcessLauncher(std::string bin_dir);

  /// The step's command line: the program's file name, then each argument in
  /// single quotes, one line.
  std::string describe(const TradeStudySpec& spec, const StudyStep& step) const override;
  /// posix_spawn with stdout and stderr appended to step.log.
  std::size_t start(const TradeStudySpec& spec, const StudyStep& step) override;
  /// wait4 for any child this launcher started.
  StudyStepEnd wait_any() override;

  /// The command line of a step: the program (in bin_dir) and its arguments.
  std::vector<std::string> argv(const TradeStudySpec& spec, const StudyStep& step) const;

 private:
  struct Child {
    std::chrono::steady_clock::time_point start;
    std::string program;
  };
  std::string bin_dir_;
  std::map<long, Child> children_;  ///< by process id
};

}  // namespace polydem::cli
