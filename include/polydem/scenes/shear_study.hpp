#pragma once
// The paper's four stages of the direct shear test on a World:
//   1. random placement at reduced size in a column above the box,
//   2. growth to full size by radius expansion under gravity and a free
//      surface, with local damping and the interparticle friction lowered
//      (growth.friction), then settling with the material's friction restored
//      until the unbalanced force ratio is small,
//   3. loading: the plate under servo control brings the sample to the
//      normal stress (on the nominal area L W) and holds it until the sample
//      is at rest under it (LoadingReport); a stress whose loading does not
//      get there within loading.max_steps fails and is not sheared,
//   4. shearing: the lower half moves at the shear rate, the upper half is
//      held, the plate keeps the normal stress.
// Stages 1-2 make one prepared sample; every normal stress starts from a copy
// of it.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "polydem/dynamics/world.hpp"
#include "polydem/gradation/particle_library.hpp"
#include "polydem/scenes/shear_box.hpp"
#include "polydem/scenes/shear_test_spec.hpp"

namespace polydem {

/// The dynamics left its limits (BlowUpError) during a stage; names the stage.
struct StageBlowUp : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Progress of a stage: (stage name, steps done, steps expected; 0: unknown).
using StageProgress = std::function<void(const std::string& stage, std::int64_t done, std::int64_t expected)>;

struct PreparedSample {
  World world;
  ShearBoxWalls walls;
  Representation representation = Representation::polyhedron;
  std::size_t particles = 0;
  double solid_volume = 0;    ///< [m^3]
  double d50 = 0;             ///< mass-median sieve size [m]
  double d_max = 0;           ///< largest sieve size [m]
  double dt = 0;              ///< time step of stages 2-4 [s]
  std::string dt_limit;       ///< what limited it
  double height = 0;          ///< top of the settled sample (highest particle top) [m]
  double void_ratio = 0;      ///< box footprint x height / solid - 1 after growth
  double placement_scale = 0, placement_solid_fraction = 0;
  std::int64_t growth_steps = 0;
  double growth_unbalanced_ratio = 0;
  double growth_wall_s = 0;
  double growth_friction = 0; ///< interparticle friction while the grains grew
};

/// The two area conventions of the direct shear test. Shear and normal stress
/// are always divided by the same one: the nominal area L W (the paper's; the
/// main fit, and what the servo holds) or the corrected area W (L - |d|) of
/// the halves' overlap at shear displacement d [m].
double nominal_area(const ShearBox& box);                 ///< L W [m^2]
double corrected_area(const ShearBox& box, double d);     ///< W (L - |d|) [m^2], at least 1e-9 L W
/// The void ratio of solids of volume solid_volume [m^3] filling the nominal
/// box L W (lower + gap + upper height): the sample's target, L W H / V_s - 1.
double void_ratio_of_box(const ShearBox& box, double solid_volume);

/// One row of a normal stress's time series. Box forces are means since the
/// last row; "_now" figures are the row's step alone. Stresses without
/// "corrected" in their name are on the nominal area L W.
struct ShearRecord {
  double time = 0;                  ///< since the start of shearing [s]
  double shear_displacement = 0;    ///< lower box displacement d [m]
  double shear_force = 0;           ///< horizontal (x) force of the particles on the upper sides and plate [N]
  double plate_force = 0;           ///< vertical force of the particles on the plate [N]
  double shear_stress_kpa = 0;      ///< shear_force / (L W)
  double plate_stress_kpa = 0;      ///< plate_force / (L W): what the servo holds
  double shear_stress_corrected_kpa = 0;  ///< shear_force / (W (L - d))
  double plate_stress_corrected_kpa = 0;  ///< plate_force / (W (L - d))
  double plane_normal_stress_kpa = 0;  ///< (plate + upper wall vertical force + upper weight) / (L W)
  double wall_vertical_force = 0;   ///< vertical force the particles exert on the upper side walls [N]
  double vertical_displacement = 0; ///< plate height - plate height at the start of shearing [m] (+: dilation)
  /// The shear stress at this step alone, twice: from the box (upper walls and
  /// plate) and from the contacts across the shear plane (the lower half on
  /// the bodies above it). They agree up to the upper half's inertia.
  double box_shear_stress_now_kpa = 0, plane_shear_stress_now_kpa = 0;
  /// Likewise the normal stress on the plane: from the force balance of the
  /// upper half (plate, upper walls, weight) and from the contacts across it.
  double balance_normal_stress_now_kpa = 0, plane_normal_stress_now_kpa = 0;
  double coordination = 0;
  double unbalanced_ratio = 0;
  EnergyTerms energy;
};

/// Sets the record's forces and its stresses on both areas from the interval
/// means of the horizontal force on the upper box (sides and plate) and the
/// plate's vertical force [N] at shear displacement d [m] from the start of
/// shearing, the halves being offset by offset0 [m] then (the corrected area
/// is that of the halves' overlap, W (L - |offset0 + d|)).
void set_box_stresses(ShearRecord& rec, const ShearBox& box, double d, double shear_force, double plate_force,
                      double offset0 = 0);

/// Peak and residual of one curve, read as a laboratory reads them.
struct CurveFigures {
  /// Largest mean of the shear stress over a moving window of shear
  /// displacement (spec.peak_window; the whole curve when it is shorter).
  double peak_shear_stress_kpa = 0;
  double peak_shear_displacement_m = 0;  ///< mean displacement of that window's rows [m]
  double normal_stress_at_peak_kpa = 0;  ///< mean normal stress over the same rows (same area)
  /// Means over the rows in the last spec.residual_fraction of the displacement reached.
  double residual_shear_stress_kpa = 0, residual_normal_stress_kpa = 0;
  std::size_t peak_first = 0, peak_last = 0;  ///< the window's rows [first, last)
};
/// The figures of the curve (d[i] [m], tau[i], sigma[i] [kPa]), d ascending.
/// window [m] > 0, residual_fraction in (0, 1]. An empty curve gives zeros.
CurveFigures read_curve(const std::vector<double>& d, const std::vector<double>& tau,
                        const std::vector<double>& sigma, double window, double residual_fraction);

/// How the loading stage ended, by its criteria (loading.* keys): over the
/// last window of loading.hold_steps steps, the plate stress is within
/// loading.tolerance of the target (mean; every sample within 5 tolerances),
/// the plate's mean speed is below loading.velocity_fraction x the shear
/// rate, and the horizontal force on the upper box is below
/// loading.horizontal_fraction x the plate force.
struct LoadingReport {
  bool converged = false;       ///< all three criteria met before loading.max_steps
  std::int64_t steps = 0;
  double window_s = 0;          ///< the window's time [s]
  double plate_stress_kpa = 0;  ///< mean over the window (nominal area)
  double stress_error = 0;      ///< |mean - target| / target
  double worst_stress_error = 0;  ///< largest |sample - target| / target in the window
  /// |plate height change over the window| / window time / shear rate.
  double plate_speed_ratio = 0;
  /// |mean horizontal force on the upper sides and plate| / mean plate force.
  double horizontal_force_ratio = 0;
  double shear_stress_kpa = 0;  ///< mean horizontal force / (L W): the shear stress at the start of shearing
  int plate_bodies = 0;         ///< bodies touching the plate
  int plate_contacts = 0;       ///< contact records on the plate (the manifold law: up to 4 per body)
  double plate_stiffness = 0;   ///< the servo's measured stiffness of the plate contacts [N/m]
  /// The halves' offset at the start of shearing [m] (the lower half's x
  /// servo zeroes the horizontal force during loading).
  double pre_shear_offset_m = 0;
};

struct StressResult {
  double normal_stress_kpa = 0;            ///< the target (plate force / (L W))
  CurveFigures nominal;                    ///< shear and normal stress on L W: the main fit
  CurveFigures corrected;                  ///< both on W (L - d): the second fit
  double plane_normal_stress_at_peak_kpa = 0;  ///< force-balance normal stress (L W) over the nominal peak's window
  double wall_vertical_force_at_peak = 0;  ///< [N], mean over the nominal peak's window
  double max_dilation_m = 0;               ///< highest rise of the plate above its height at the start [m]
  double max_contraction_m = 0;            ///< deepest sinking of the plate below that height (>= 0) [m]
  /// Largest rise of the plate above its lowest point before it [m]: the
  /// dilation of a sample that first contracts.
  double dilation_after_contraction_m = 0;
  /// Void ratio L W h / V_solid - 1 with h the plate's height after loading
  /// (the loaded sample's top: not the highest grain) [-]; and h [m].
  double void_ratio_after_loading = 0, height_after_loading = 0;
  double upper_box_height = 0;            ///< the upper side walls used [m]
  double shear_rate = 0;                  ///< [m/s]
  double inertial_number = 0;             ///< (v / h) d50 sqrt(rho / sigma)
  std::int64_t loading_steps = 0, steps = 0;
  bool loading_converged = false;         ///< loading met every criterion within loading.max_steps
  LoadingReport loading;
  double wall_s = 0, particle_steps_per_s = 0;
  double energy_balance_error = 0;        ///< |balance| / max(work and dissipation) during shear
  /// Empty, or why the run stopped early: a blow-up (stage, body, step, what
  /// exceeded), or loading that did not meet its criteria within
  /// loading.max_steps (then nothing is sheared). The test is left out of fits.
  std::string failure;
  std::vector<ShearRecord> series;
};

/// Stages 1-2. Throws std::invalid_argument for a library or scene that
/// cannot be prepared (placement impossible: names the scene file),
/// std::runtime_error when the dynamics blows up (names the stage).
PreparedSample prepare_sample(const ShearTestSpec& spec, const ParticleLibrary& lib, const StageProgress& progress);

/// The shear rate a scene asks for: spec.shear_rate, or (0) the rate that
/// gives spec.target_inertial_number at the smallest normal stress for a
/// sample of the given height [m] (the loaded height: each stress's own).
double shear_rate_for(const ShearTestSpec& spec, const PreparedSample& sample, double height);
double inertial_number(double rate, double height, double d50, double density, double sigma_pa);

/// Stages 3-4 for one normal stress as a value that can be stopped, saved and
/// continued: everything the loops carry between steps is here, so a run
/// continued from a copy (or from save_stress_run bytes) gives bitwise the
/// same result as one that never stopped.
struct StressRun {
  enum class Stage : std::uint8_t { load, shear, done };
  Stage stage = Stage::load;
  World world;
  ShearBoxWalls walls;
  StressResult result;           ///< filled as the run goes (series, loading figures)
  std::int64_t loading_step = 0, shear_step = 0, shear_steps = 0;
  /// One loading sample per servo update, the last window of them.
  struct LoadSample {
    double plate_force = 0;      ///< [N]
    double shear_force = 0;      ///< horizontal force on the upper sides and plate [N]
    double plate_z = 0;          ///< [m]
  };
  std::vector<LoadSample> recent;
  bool loaded = false;
  double plate_stiffness = 0;    ///< the servo's measured stiffness of the plate contacts [N/m] (0: not yet)
  double plate_z0 = 0;           ///< plate height at the start of shearing [m]
  double offset0 = 0;            ///< the halves' offset at the start of shearing [m]
  BoxForces interval;            ///< box forces summed since the last row
  int interval_samples = 0;
  double max_work = 0;           ///< for the energy balance error
  double elapsed_s = 0;          ///< wall time spent so far
};

/// The run at its first step: a copy of the prepared sample with the plate.
StressRun start_normal_stress(const ShearTestSpec& spec, const PreparedSample& sample, double normal_stress_kpa);
/// Advances until done (true) or until `pause` (asked between servo updates)
/// returns true (false: the run can be saved and continued later).
/// `frame`, when set, is called every spec.vtk_every shear steps (and at the
/// start of shearing) with the run and the frame number.
bool continue_normal_stress(const ShearTestSpec& spec, const PreparedSample& sample, StressRun& run,
                            const StageProgress& progress, const std::function<bool()>& pause,
                            const std::function<void(const StressRun&, std::int64_t)>& frame = {});
/// The curve figures of r.series (nominal and corrected peak and residual,
/// the force balance over the nominal peak's window, dilation).
void read_stress_curves(StressResult& r, const ShearTestSpec& spec);
/// The figures of a finished run (read_stress_curves, rates).
StressResult finish_normal_stress(const PreparedSample& sample, StressRun& run, const ShearTestSpec& spec);

/// Stages 3-4 for one normal stress, from a copy of the prepared sample
/// (start, continue without pause, finish).
StressResult run_normal_stress(const ShearTestSpec& spec, const PreparedSample& sample, double normal_stress_kpa,
                               const StageProgress& progress);

}  // namespace polydem
