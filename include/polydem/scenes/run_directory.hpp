#pragma once
// The run directory of a polyshear run, apart from what is written into it:
// what an earlier run may have left there and whether this run may replace it
// (the policy), what its checkpoints belong to (the identity), and what is
// left behind when a run fails before it got going. The results themselves
// are written by shear_run.cpp through io's AtomicFileSet.
//   DIR/summary.json    the results of a finished run
//   DIR/checkpoints/    an unfinished run: run.json (its identity), the
//                       prepared sample, the stresses part way or done
#include <filesystem>
#include <string>
#include <vector>

namespace polydem {

/// What the checkpoints of a run belong to: a resumed run must match all of it.
struct RunIdentity {
  std::string scene;                   ///< the scene file (absolute, normalised)
  std::string library;                 ///< the particle library (absolute, normalised)
  std::vector<double> stresses;        ///< the normal stresses run [kPa], in order
  int threads = 1;                     ///< time.threads (a resume continues bitwise only on the same count)
  std::vector<std::string> overrides;  ///< the --set SECTION.KEY=VALUE overrides, in order
};

/// The identity saved in dir/checkpoints/run.json. Throws std::invalid_argument
/// naming the file when there is none or it cannot be read.
RunIdentity read_run_identity(const std::string& dir);

class RunDirectory {
 public:
  /// Opens `dir` for a run.
  /// - resume: dir must hold checkpoints/ (std::invalid_argument otherwise);
  ///   nothing in it is changed here.
  /// - otherwise: a summary.json (a finished run) or a checkpoints/ folder (an
  ///   unfinished one) is refused with std::invalid_argument unless `force`,
  ///   which removes checkpoints/ (earlier results stay until new ones replace
  ///   them); then dir and its missing parents are created
  ///   (std::runtime_error when that fails).
  RunDirectory(std::string dir, bool force, bool resume);
  /// Unless keep() or complete() was called (a run that failed before it got
  /// going) and the run is not a resume: removes checkpoints/ and every
  /// directory the constructor created, those that are then empty. What was
  /// there before is left as it was (less checkpoints/ under force).
  ~RunDirectory();
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;

  const std::filesystem::path& path() const { return dir_; }
  std::filesystem::path checkpoints() const { return dir_ / "checkpoints"; }

  /// A fresh run writes `id` to checkpoints/run.json (creating checkpoints/).
  /// A resumed run checks it against the saved one and throws
  /// std::invalid_argument naming the file and the first field that differs.
  void bind(const RunIdentity& id);
  /// The run got going (its first checkpoint is written): from now on the
  /// directory and its checkpoints stay, whatever happens (a resume picks up
  /// from them).
  void keep() { kept_ = true; }
  /// The run is complete (its results are committed): removes checkpoints/
  /// and keeps the directory.
  void complete();

 private:
  std::filesystem::path dir_;
  bool resume_ = false, kept_ = false;
  std::vector<std::filesystem::path> created_;  ///< deepest first
};

}  // namespace polydem
