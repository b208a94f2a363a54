#pragma once
// The speed/accuracy trade study behind `polyshear study` (docs/tradeoff.md):
// a reduced direct shear scene run over one knob at a time (representation,
// contact law, tessellation, time step, shear rate, sample size, fines), the
// other knobs held at the reference setting, several seeds per setting.
//
// Every run is two steps, the setting's library and its shear test (one
// normal stress), which a StudyLauncher runs: `polyshear study` runs them as
// child processes, polygen and polyshear (tools/polyshear_study.cpp), so that
// each run's cost is its own (wall time, CPU time and peak resident memory
// from the operating system). This library starts no program itself.
// Accuracy comes from each run's summary.json and stress series. A run
// directory that already holds its results is reused, so an interrupted study
// continues where it stopped.
#include <cstddef>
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
  double inertial_number = 0;        ///< of the shear (summary.json: (v / h) d50 sqrt(rho / sigma))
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
  StudyStat wall_s, cpu_s, peak_rss_mb, particle_steps_per_s, peak, residual, dilation, energy, inertial_number;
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
  int jobs = 2;            ///< runs side by side, each on time.threads of the scene
  std::vector<std::string> only;  ///< run only these knobs (names); empty: all
  bool progress = true;
};

/// One step of one run: build its library, or run its shear test on it.
struct StudyStep {
  enum class Kind { library, shear };
  Kind kind = Kind::library;
  std::uint64_t seed = 0;    ///< the library's seed and the packing's
  StudyOptions options;      ///< the setting's options merged over the reference's
  std::string library;       ///< the library file: the library step writes it, the shear step reads it
  std::string run_dir;       ///< the shear step's run directory (summary.json and the series go there)
  std::string log;           ///< file the step's messages are appended to
};

/// How a step ended, as the launcher measured it.
struct StudyStepEnd {
  std::size_t ticket = 0;    ///< what start() returned for the step
  bool succeeded = false;    ///< it ran to the end and reported success
  std::string how;           ///< what ran and how it ended, for messages ("polygen exit 1", "polyshear signal 9")
  double wall_s = 0;         ///< wall time from start to end [s]
  double cpu_s = 0;          ///< user + system CPU time [s]
  double peak_rss_mb = 0;    ///< peak resident memory [MB]
};

/// Runs the study's steps; the caller supplies it (polyshear's runs polygen
/// and polyshear as child processes). run_trade_study calls it from one
/// thread: at most options.jobs steps are started and not yet returned by
/// wait_any() at any time.
class StudyLauncher {
 public:
  virtual ~StudyLauncher() = default;
  /// The step as one line of text ending in a newline that names everything
  /// its result depends on (for polyshear: the command line without the
  /// programs' folder). A run directory is reused only when the text saved
  /// in it equals that of its steps now.
  virtual std::string describe(const TradeStudySpec& spec, const StudyStep& step) const = 0;
  /// Starts the step and returns at once with a ticket that names it.
  /// Throws std::runtime_error when it cannot be started.
  virtual std::size_t start(const TradeStudySpec& spec, const StudyStep& step) = 0;
  /// Blocks until one started step ends (whichever ends first) and says how.
  /// Throws std::runtime_error when none can be waited for.
  virtual StudyStepEnd wait_any() = 0;
};

/// Runs (or reuses) every run of the study through `launcher` and writes
/// out_dir/tradeoff.md, tradeoff.csv, runs.csv and one SVG per knob (cost vs
/// difference from the finest setting). Throws std::invalid_argument for a
/// bad study or options, and passes on the launcher's std::runtime_error
/// when a step cannot be started.
TradeStudyResult run_trade_study(const TradeStudySpec& spec, const TradeStudyOptions& options,
                                 StudyLauncher& launcher);

}  // namespace polydem
