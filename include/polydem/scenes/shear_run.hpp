#pragma once
// The direct shear pipeline behind `polyshear`: scene file -> library ->
// the four stages (scenes/shear_study.hpp) -> outputs in a run directory:
//   summary.json          per normal stress and the Mohr-Coulomb fits
//   stress_<s>kpa.csv     time series of each normal stress
//   shear_curves.svg, dilation.svg, mohr_coulomb.svg
//   prepared.vtp, vtk/ frames and their .pvd   for ParaView (unless output.vtk = false)
// Tools call this and print; they hold no pipeline logic of their own.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "polydem/scenes/mohr_coulomb.hpp"
#include "polydem/scenes/shear_study.hpp"

namespace polydem {

struct ShearRunOptions {
  std::string out_dir = "out/polyshear";
  /// Run only these normal stresses [kPa] (each must be one of the scene's); empty: all.
  std::vector<double> stresses;
  bool force = false;     ///< replace an existing run directory's results
  bool progress = true;   ///< progress lines on stderr
  /// Continue the run saved in out_dir/checkpoints (same scene, library and
  /// thread count): the prepared sample and every stress resume where they
  /// stopped, and the result equals the uninterrupted run bitwise.
  bool resume = false;
};

/// Asks every running study to write its checkpoints and stop (throwing
/// ShearInterrupted). Async-signal-safe: call it from a SIGINT handler.
void request_shear_stop();

struct ShearInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ShearRunResult {
  PreparedSample sample_info;  ///< the prepared sample (its World is not kept: empty)
  std::vector<StressResult> tests;
  bool has_fit = false;
  /// The main fit: windowed peak shear stress vs the plate stress over the
  /// same window, both on the nominal area L W (the paper's convention).
  MohrCoulombFit mohr_coulomb;
  /// The same on the corrected area W (L - d) for both stresses.
  MohrCoulombFit mohr_coulomb_corrected;
  /// Nominal peak vs the shear plane's normal stress from the force balance (L W).
  MohrCoulombFit mohr_coulomb_force_balance;
  std::vector<std::string> warnings;
  std::string summary_path;
  double wall_s = 0;
  /// The process's CPU time (user + system, all threads) [s] and its peak
  /// resident memory [MB] when the run ended (a resumed run: since the resume).
  double cpu_s = 0, peak_rss_mb = 0;
  std::size_t failed() const {
    std::size_t n = 0;
    for (const StressResult& t : tests) n += !t.failure.empty();
    return n;
  }
};

/// The three fits of the tests without a failure (has_fit: at least two
/// distinct normal stresses), from each test's curve figures.
void fit_strength(ShearRunResult& r);

/// Runs the study into options.out_dir and writes every output atomically.
/// Checkpoints go to out_dir/checkpoints/ (the prepared sample once, each
/// running stress every spec.checkpoint_seconds and on request_shear_stop());
/// they are removed when the study completes.
/// Refuses (std::invalid_argument) a directory that already holds a
/// summary.json unless options.force, or checkpoints unless force or resume
/// (scenes/run_directory.hpp). A run that fails before its first checkpoint
/// (a library that does not open, a sample that cannot be placed or
/// prepared) leaves no directory it made and no checkpoints, so the next try
/// needs neither --force nor --resume. Throws std::invalid_argument for input
/// that cannot be run (naming the scene file or library), std::runtime_error
/// for output failures and blow-ups (naming the stage). The normal stresses
/// run side by side as TBB tasks; the tests come back in the order run, each
/// the same at any spec.threads.
ShearRunResult run_shear_test(const ShearTestSpec& spec, const ShearRunOptions& options);

/// The scene file (returned), library, stresses and --set overrides of the
/// unfinished run in run_dir, for --resume. Throws std::invalid_argument when
/// there is none.
std::string resume_scene(const std::string& run_dir, std::string* library, std::vector<double>* stresses,
                         std::vector<std::string>* overrides = nullptr);

/// The paper's central comparison: the same scene run on libraries of the
/// same gradation and seed as spheres, clumps and polyhedra (any subset, at
/// least two), each into out_dir/<representation>/, then one table
/// (compare.json, compare.csv) and one plot (compare.svg) of peak strength
/// and friction angle side by side.
struct ShearComparison {
  std::vector<std::pair<Representation, ShearRunResult>> runs;
  std::string table_path, plot_path;
};
ShearComparison compare_representations(const ShearTestSpec& spec,
                                        const std::vector<std::pair<Representation, std::string>>& libraries,
                                        const ShearRunOptions& options);

/// Merges single-stress run directories (polyshear --stress) into one
/// summary with the Mohr-Coulomb fit, written to out_dir/summary.json.
ShearRunResult merge_shear_runs(const std::vector<std::string>& run_dirs, const std::string& out_dir, bool force);

}  // namespace polydem
