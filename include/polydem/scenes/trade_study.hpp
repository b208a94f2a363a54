#pragma once
// The speed/accuracy trade study behind `polyshear study` (docs/tradeoff.md):
// a reduced direct shear scene run over one knob at a time (representation,
// contact law, tessellation, time step, shear rate, sample size, fines), the
// other knobs held at the reference setting, several seeds per setting.
//
// Every run is two child processes, polygen (the setting's library) and
// polyshear (one normal stress), so that each run's cost is its own: wall
// time, CPU time and peak resident memory come from the operating system
// (wait4), accuracy from the run's summary.json and stress series. A run
// directory that already holds its results is reused, so an interrupted study
// continues where it stopped.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace polydem {

/// Options of one setting, merged over the reference's: polygen's command-line
/// options (name without "--" -> value) and scene overrides ("section.key" ->
/// value in TOML syntax, as polyshear --set takes them).
struct StudyOptions {
  std::map<std::string, std::string> polygen;
  std::map<std::string, std::string> scene;
};

struct StudySetting {
  std::string label;
  StudyOptions options;
  bool reference = false;  ///< the reference setting itself: its runs are shared by every knob
};

struct StudyKnob {
  std::string name;
  std::string finest;  ///< label of the setting the others are compared with
  std::vector<StudySetting> settings;
};

struct TradeStudySpec {
  std::string source;          ///< the study file, for messages
  std::string title;
  std::string scene;           ///< the reference scene file (resolved against the study file)
  std::string gradation;       ///< gradation file for polygen (resolved likewise)
  StudyOptions reference;      ///< the reference library options and scene overrides
  std::vector<std::uint64_t> seeds;  ///< polygen --seed and packing.seed of each run
  double normal_stress_kpa = 100;
  std::vector<StudyKnob> knobs;
};

/// Reads a study file (TOML, samples/study/tradeoff.toml). Throws
/// std::invalid_argument naming the file and key on any error.
TradeStudySpec read_trade_study(const std::string& path);

/// The figures of one run (one setting, one seed).
struct StudyRun {
  std::string knob, label;
  std::uint64_t seed = 0;
  std::string dir;
  bool ok = false;
  std::string failure;               ///< why not ok (names the log file)
  std::size_t particles = 0;
  double library_wall_s = 0;         ///< polygen
  double wall_s = 0, cpu_s = 0;      ///< polyshear: wall and user + system CPU time [s]
  double peak_rss_mb = 0;            ///< polyshear's peak resident memory [MB]
  double particle_steps_per_s = 0;   ///< over loading and shearing, per wall second
  std::int64_t steps = 0;
  double dt = 0;                     ///< [s]
  bool loading_converged = false;    ///< the servo met its tolerance before shearing
  double peak_angle_deg = 0;         ///< atan(tau_peak / sigma_n), sigma_n the target (summary.json)
  double residual_angle_deg = 0;     ///< atan(tau_residual / sigma_n)
  /// The same from the series, row by row against the plate stress of the row:
  /// max atan(tau / sigma_plate) over rows with sigma_plate > sigma_n / 2, and
  /// atan(sum tau / sum sigma_plate) over the last 20 % of the displacement.
  double mobilised_peak_deg = 0, mobilised_residual_deg = 0;
  double dilation_angle_deg = 0;     ///< steepest rise of the plate, atan(dh / dx), over 10 % of the displacement
  double energy_balance_error = 0;
};

/// Mean and sample standard deviation over the seeds of one setting.
struct StudyStat {
  double mean = 0, sd = 0;
  int n = 0;
};

struct StudyRow {
  std::string knob, label;
  bool reference = false, finest = false;
  int runs = 0, failed = 0, loaded = 0;  ///< runs, failed runs, runs whose loading converged
  std::size_t particles = 0;  ///< of the first seed
  /// peak and residual: the mobilised angles (StudyRun::mobilised_*).
  StudyStat wall_s, cpu_s, peak_rss_mb, particle_steps_per_s, peak, residual, dilation, energy;
  /// Mean difference from the knob's finest setting, and its standard error
  /// sqrt(sd^2 / n + sd_f^2 / n_f): a difference well inside ~2 standard
  /// errors is not distinguishable from seed noise.
  double d_peak = 0, d_residual = 0, d_dilation = 0, se_peak = 0, se_residual = 0, se_dilation = 0;
};

struct TradeStudyResult {
  std::vector<StudyRun> runs;
  std::vector<StudyRow> rows;
  std::string table_path, csv_path;
  std::vector<std::string> plot_paths;
  double wall_s = 0;
};

struct TradeStudyOptions {
  std::string out_dir = "out/study";
  std::string bin_dir;     ///< where polygen and polyshear are (the running polyshear's folder)
  int jobs = 2;            ///< runs side by side, each on time.threads of the scene
  std::vector<std::string> only;  ///< run only these knobs (names); empty: all
  bool progress = true;
};

/// Runs (or reuses) every run of the study and writes out_dir/tradeoff.md,
/// tradeoff.csv, runs.csv and one SVG per knob (cost vs difference from the
/// finest setting). Throws std::invalid_argument for a bad study and
/// std::runtime_error when a child process cannot be started.
TradeStudyResult run_trade_study(const TradeStudySpec& spec, const TradeStudyOptions& options);

}  // namespace polydem
