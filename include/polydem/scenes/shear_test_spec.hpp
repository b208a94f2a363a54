#pragma once
// The direct shear test as a user describes it (scene file, docs/scene-format.md).
// Every field has the unit and default of the scene-format table.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "polydem/contact/material.hpp"
#include "polydem/dynamics/contact_law.hpp"

namespace polydem {

struct ShearBox {
  double length = 0.3;        ///< along the shear direction x [m]
  double width = 0.3;         ///< y [m]
  double lower_height = 0.1;  ///< lower box, which moves [m]
  double upper_height = 0.1;  ///< upper box, loaded and held horizontally [m] (nominal)
  double gap = 0.0;           ///< opening between the halves [m]
  double height() const { return lower_height + gap + upper_height; }
};

/// Friction of the box against the particles, separately from the particles'
/// own (issue: the box must not carry the sample). Frictionless by default.
struct BoxFriction {
  double walls = 0.0;   ///< the eight side walls and the floor
  double plate = 0.0;   ///< the loading plate
};

/// Damping of one stage: PFC local damping and the restitution of the normal dashpot.
struct StageDamping {
  double local = 0.0;        ///< alpha in [0, 1)
  double restitution = 1.0;  ///< e in (0, 1]
};

struct ShearTestSpec {
  std::string source;        ///< the scene file, for messages
  std::vector<std::string> overrides;  ///< the "section.key=value" overrides applied to it (recorded in outputs)
  std::string library_path;  ///< particle library, resolved against the scene file's folder
  ShearBox box;
  ContactMaterial material;
  BoxFriction box_friction;
  ContactLaw law = ContactLaw::manifold;
  /// The volume law's calibration (contact.volume_calibration; LawSettings).
  VolumeCalibration volume_calibration = VolumeCalibration::largest_face;
  double gravity = 9.81;  ///< [m/s^2], along -z
  /// Manifold law: a contact is held while the bodies have moved relative
  /// to each other by at most this fraction of its depth at the last query
  /// (contact.hold_fraction; ManifoldSettings::hold_fraction). 0: query and
  /// clip every step, the default: at 0.1 the quick start's fit fell to r2
  /// 0.91 with energy errors of 0.08-0.11 (docs/contact-laws.md, "Held contacts").
  double hold_fraction = 0.0;

  std::vector<double> normal_stress_kpa{50, 100, 150, 200};
  /// Lower box velocity [m/s]; 0: chosen so that the inertial number is
  /// target_inertial_number for the smallest stress.
  double shear_rate = 0;
  double target_inertial_number = 5e-4;
  double max_shear_displacement = 0.03;   ///< [m]
  /// Peak = the largest mean of the shear stress over a moving window of this
  /// much shear displacement [m] (test.peak_window).
  double peak_window = 5e-4;
  /// Residual = the mean over the last this fraction of the displacement (test.residual_fraction).
  double residual_fraction = 0.1;

  // Packing and growth (stages 1-2).
  double initial_scale = 0.5;     ///< particles placed at this fraction of their size, then grown
  int placement_attempts = 5000;  ///< random tries per particle before placement fails
  /// Placement column height / nominal box height: the particles are placed
  /// at reduced size in a taller column and grown under a free surface.
  double placement_height_factor = 2.0;
  int growth_steps = 20000;               ///< steps over which the scale rises to 1
  double settle_unbalanced_ratio = 1e-2;  ///< growth ends once below this (after the scale reaches 1)
  /// ... and the kinetic energy is below this x (total weight x d50).
  double settle_kinetic_ratio = 1e-4;
  int max_settle_steps = 40000;
  StageDamping growth_damping{0.7, 0.5};
  /// Interparticle friction while the grains grow (growth.friction); the
  /// material's friction is restored for the settling. Unset: the
  /// material's (no lowering); 0: the densest packing radius expansion
  /// reaches (PFC practice).
  std::optional<double> growth_friction;
  /// Steps the grown packing may take at growth.friction before the
  /// material's friction is restored (growth.relax_steps): the grains reach
  /// full size only at the growth's last step, still moving, and restoring
  /// the friction then locks them where they are. Ends early once the
  /// kinetic energy is below settle_kinetic_ratio x weight x d50. 0: none;
  /// nothing to relax when growth.friction is the material's.
  int relax_steps = 0;

  // Loading and shearing (stages 3-4).
  /// PFC servo gain factor: G = alpha A / (k dt), k the plate contacts'
  /// measured stiffness (sum of normal force / depth). 0.3: on the tiny
  /// scene (polyhedra, manifold law, 100 kPa) the plate stress while shearing
  /// ranged over 91-169 kPa (113 over the peak window) at 0.5, 81-101 kPa
  /// (100.3) at 0.3.
  double servo_alpha = 0.3;
  /// Loading ends once, over a window of servo_hold_steps steps, the mean
  /// plate stress is within this x target (every sample within 5 x this) ...
  double servo_tolerance = 0.02;
  int servo_hold_steps = 2000;
  /// ... the plate's mean speed over the window is below this x the shear rate ...
  double loading_velocity_fraction = 0.05;
  /// ... and the mean horizontal force on the upper box (sides and plate) is
  /// below this x the mean plate force.
  double loading_horizontal_fraction = 0.02;
  /// Loading that has not met the criteria by then fails (that stress is not sheared).
  int max_loading_steps = 100000;
  StageDamping loading_damping{0.7, 0.5};
  StageDamping shear_damping{0.0, 0.3};

  /// Times the critical step (a one-contact bound, dynamics/time_step.hpp).
  /// 0.2: 0.1 of this bound is 0.06-0.1 of the former estimate (cut
  /// particles to spheres), near the 0.05 at which the trade study's samples
  /// did not load; 0.2 is 0.12-0.19 of it, inside the range the study found
  /// equal in strength (docs/tradeoff.md, "time step"; docs/dynamics.md).
  double dt_safety = 0.2;
  double dt = 0;           ///< [s]; 0: automatic
  int threads = 2;
  int output_every = 500;  ///< steps between CSV rows during shear
  int vtk_every = 0;       ///< steps between VTK frames (0: none)
  bool write_vtk = true;   ///< false: no VTK file at all (prepared sample, frames)
  bool write_sample_csv = false;  ///< true: the prepared sample's bodies as prepared.csv (for a second code)
  double checkpoint_seconds = 600;  ///< wall time between checkpoints of a running stress
  std::uint64_t seed = 1;
};

/// Reads a TOML scene file. Throws std::invalid_argument naming the file, the
/// key and the expected value on any error (missing file, unknown key with
/// the nearest valid key suggested, wrong type, out-of-range value).
/// `overrides` ("section.key=value", value in TOML syntax) replace or add
/// keys of the file before it is checked, with the same checks.
ShearTestSpec read_shear_test_spec(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace polydem
