#pragma once
// The DEM world: rigid bodies (polyhedra, spheres, clumps), walls, persistent
// contacts, contact laws and the time integrator. See docs/dynamics.md.
//
// Units SI; world frame; a body's frame is its principal frame with the
// centroid at the origin. A World is a plain value: copying it copies the
// whole state (bodies, shapes, contacts with their springs and caches, walls,
// energy sums, step count), and the copy continues bitwise like the original.
// save() / restore() do the same through a byte buffer (checkpoints).
// Results are bitwise reproducible for the same input, whatever `threads`.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "polydem/contact/convex_contact.hpp"
#include "polydem/contact/manifold.hpp"
#include "polydem/dynamics/body.hpp"
#include "polydem/dynamics/contact_law.hpp"
#include "polydem/dynamics/energy.hpp"
#include "polydem/dynamics/rotation.hpp"
#include "polydem/dynamics/time_step.hpp"
#include "polydem/dynamics/wall.hpp"
#include "polydem/geometry/convex_shape.hpp"
#include "polydem/geometry/pose.hpp"

namespace polydem {

/// What stops a run (BlowUpError) instead of letting it write NaN.
struct BlowUpLimits {
  double max_speed = 1e3;             ///< [m/s], translational, and |omega| r for rotation
  double max_overlap_fraction = 0.5;  ///< contact depth / bounding radius of the smaller body
  /// A fixed step (settings.dt > 0) above this fraction of the critical
  /// estimate (time_step().critical) is refused: step() throws BlowUpError
  /// naming dt, the critical step and the limiting body before stepping.
  /// The estimate is a lower bound on the stability limit of one contact
  /// (time_step.hpp; exact for a frictionless corner or a sphere on a wall),
  /// so at 1 every refused step is one that some single contact of these
  /// bodies cannot take. Raise this (or set infinity) to run above it.
  double max_dt_fraction = 1.0;
};

/// The Verlet list's candidate search (WorldSettings::pair_search).
enum class PairSearch : std::uint8_t { automatic, sort_and_sweep, bvh };

struct WorldSettings {
  LawSettings laws;
  Vec3 gravity = Vec3::Zero();  ///< [m/s^2]
  double dt = 0;                ///< time step [s]; 0: automatic (estimate_time_step() * safety)
  /// Applied to the critical step when dt is automatic, in (0, 1]. It covers
  /// what the one-contact bound does not: a body under z simultaneous
  /// contacts is stable up to about sqrt(1 / z) of it (0.2: z <= 25), and
  /// nonlinear laws. 0.2: a normal contact of two equal spheres spans ~9
  /// steps (docs/dynamics.md, "Time step", for the choice).
  double safety = 0.2;
  /// Verlet skin [m]: pairs are listed when their bounding spheres come within
  /// it; the list is rebuilt once any body (or wall) moved or grew by skin / 2.
  /// 0: 0.1 x the smallest bounding radius.
  double skin = 0;
  int threads = 1;              ///< worker threads of the force and integration loops (>= 1)
  /// Time narrowphase, manifold and laws separately inside the contact loop
  /// (costs two clock reads per pair); otherwise only phase totals are timed.
  bool profile_phases = false;
  /// Integrate the orientation of spheres. A sphere's orientation enters no
  /// contact (its angular velocity does, and is always integrated), so it is
  /// off by default, as in LIGGGHTS and PFC (orientation tracking off): a
  /// sphere keeps the orientation it was placed with. Clumps and polyhedra
  /// always turn. Costs about 13 % of a sphere packing's step
  /// (docs/performance.md).
  bool sphere_orientation = false;
  /// How the Verlet list finds its candidate pairs (contact/broadphase.hpp):
  /// automatic takes sort-and-sweep below 5,000 bodies and the Embree BVH
  /// from there (sort-and-sweep on one axis grows like N^(5/3): 0.8 s against
  /// 55 ms per rebuild at 100,000, docs/broadphase.md). Both give every pair
  /// whose inflated boxes overlap, sorted, so the list, and the run, are the
  /// same bit for bit whichever finds it.
  PairSearch pair_search = PairSearch::automatic;
  BlowUpLimits limits;
  NarrowphaseSettings narrowphase;
  /// Face clipping: faces within 1.1 degrees of the normal, kept to 2.2
  /// degrees once clipped (hysteresis, ContactCache::manifold_clipped).
  ManifoldSettings manifold{
      .face_alignment = 0.9998, .face_alignment_keep = 0.99926, .face_keep_angle = 0.017453292519943295, .margin = 0.0};
};

/// Thrown by step() when a body's state leaves the limits.
class BlowUpError : public std::runtime_error {
 public:
  BlowUpError(const std::string& what, std::uint32_t body, std::int64_t step)
      : std::runtime_error(what), body(body), step(step) {}
  std::uint32_t body;
  std::int64_t step;
};

/// One contact point of the last step (force network).
struct ContactRecord {
  std::uint32_t body_a = 0;
  std::uint32_t body_b = 0;     ///< a body index, or a wall index when `wall`
  bool wall = false;
  Vec3 point = Vec3::Zero();    ///< world [m]
  Vec3 normal = Vec3::UnitZ();  ///< unit, from a to b (for walls: from the body into the wall)
  double depth = 0;             ///< [m]
  Vec3 normal_force = Vec3::Zero();      ///< on b (minus: on a) [N]
  Vec3 tangential_force = Vec3::Zero();  ///< on b [N]
  bool sliding = false;
};

/// Cumulative wall-clock time per phase [s] and narrowphase counts.
struct StepProfile {
  double broadphase = 0, narrowphase = 0, manifold = 0, laws = 0, integration = 0, total = 0;
  std::uint64_t steps = 0;
  std::uint64_t pair_queries = 0;  ///< polyhedron pairs sent to collide()
  std::uint64_t cache_hits = 0;    ///< of those, answered by the certified cached feature
  std::uint64_t held = 0;          ///< pair and wall evaluations from a held manifold, without a query (ManifoldSettings::hold_fraction)
  std::uint64_t list_rebuilds = 0; ///< Verlet list rebuilds
};

class World {
 public:
  explicit World(WorldSettings settings = {});
  ~World();
  World(const World&);
  World& operator=(const World&);
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  const WorldSettings& settings() const;
  /// Changes laws, damping, gravity, dt; takes effect at the next step.
  void set_settings(const WorldSettings& settings);

  // --- shapes and bodies -------------------------------------------------
  /// Adds a shape to the pool. It must be given in its principal frame with
  /// the centroid at the origin (as library particles are). Returns its id.
  std::uint32_t add_shape(ConvexShape shape);
  const ConvexShape& shape(std::uint32_t id) const;
  /// Mass and principal moments of a pool shape of the given density
  /// (throws if the shape is not in its principal frame to 1e-6).
  BodyMass polyhedron_mass(std::uint32_t shape, double density) const;
  static BodyMass sphere_mass(double radius, double density);

  /// Adds a body; returns its index (bodies are numbered in order of addition).
  std::uint32_t add_polyhedron(std::uint32_t shape, const BodyMass& mass, const Vec3& position,
                               const Quat4& orientation = {1, 0, 0, 0}, BodyKind kind = BodyKind::free);
  std::uint32_t add_sphere(double radius, const BodyMass& mass, const Vec3& position,
                           BodyKind kind = BodyKind::free);
  std::uint32_t add_clump(std::span<const ClumpMember> members, const BodyMass& mass, const Vec3& position,
                          const Quat4& orientation = {1, 0, 0, 0}, BodyKind kind = BodyKind::free);
  std::uint32_t add_wall(const Wall& wall);

  std::size_t body_count() const;
  std::size_t wall_count() const;
  ShapeKind shape_kind(std::uint32_t body) const;
  BodyKind kind(std::uint32_t body) const;
  /// Pool shape id of a polyhedron body (unscaled).
  std::uint32_t shape_of(std::uint32_t body) const;
  double sphere_radius(std::uint32_t body) const;  ///< scaled [m]
  std::span<const ClumpMember> clump_members(std::uint32_t body) const;  ///< unscaled
  double bounding_radius(std::uint32_t body) const;  ///< scaled [m]

  Vec3 position(std::uint32_t body) const;
  Quat4 orientation(std::uint32_t body) const;
  Pose pose(std::uint32_t body) const;  ///< body (principal) frame -> world; scale not included
  Vec3 velocity(std::uint32_t body) const;
  Vec3 angular_velocity(std::uint32_t body) const;   ///< world frame [rad/s]
  Vec3 angular_momentum(std::uint32_t body) const;   ///< world frame [kg m^2/s]
  double mass(std::uint32_t body) const;             ///< scaled [kg]
  Vec3 inertia(std::uint32_t body) const;            ///< scaled principal moments [kg m^2]
  /// Contact + gravity + applied force and torque (about the centroid) of the last step [N, N m].
  Vec3 force(std::uint32_t body) const;
  Vec3 torque(std::uint32_t body) const;

  void set_kind(std::uint32_t body, BodyKind kind);
  void set_position(std::uint32_t body, const Vec3& x);
  void set_orientation(std::uint32_t body, const Quat4& q);  ///< normalised
  void set_velocity(std::uint32_t body, const Vec3& v);
  void set_angular_velocity(std::uint32_t body, const Vec3& omega_world);
  /// External force and torque (world frame) added every step to a body (any kind but fixed).
  void set_applied_load(std::uint32_t body, const Vec3& force, const Vec3& torque = Vec3::Zero());
  /// Radius expansion: size x s, mass x s^3, inertia x s^5 relative to the
  /// body as added. Velocities are kept. s > 0.
  void set_scale(std::uint32_t body, double s);
  double scale(std::uint32_t body) const;

  Wall& wall(std::uint32_t index);  ///< geometry, velocity and friction may be changed between steps
  const Wall& wall(std::uint32_t index) const;
  void set_wall_velocity(std::uint32_t index, const Vec3& v);

  // --- stepping ----------------------------------------------------------
  /// Advances n steps. Throws BlowUpError (naming body, step and the limit)
  /// at the first step whose state leaves the limits; the state is then that
  /// step's, for inspection.
  void step(std::int64_t n = 1);
  double time() const;
  std::int64_t step_count() const;
  /// Evaluates the contact forces at the current state without advancing:
  /// force(), torque(), contacts(), the walls' forces and energy() then
  /// describe this state. Springs and dissipation sums are not advanced (the
  /// evaluation of a step of length 0), so probing poses with set_position /
  /// set_orientation and this call measures the laws' forces and energies.
  void refresh_forces();
  /// The estimate for the current bodies and settings; time_step().used is
  /// what step() uses (settings().dt when nonzero).
  TimeStepEstimate estimate_time_step() const;
  TimeStepEstimate time_step() const;

  // --- results -----------------------------------------------------------
  EnergyTerms energy() const;
  /// Sets the energy reference to now and zeroes the dissipated and work sums.
  void reset_energy();
  /// Mean |net force| over free bodies / mean |contact force| over contact points
  /// (0 when there are no contacts).
  double unbalanced_force_ratio() const;
  /// 2 x (body-body contacts) / (free bodies); a contact is a touching pair.
  double coordination_number() const;
  std::size_t contact_count() const;  ///< touching body-body pairs
  /// Bytes the World holds in the arrays of its saved state (World::save:
  /// bodies, walls, the Verlet list's pairs and slots, held manifolds, the
  /// per-shape data) and its scaled shapes, by their capacities [bytes]. The
  /// shape pool's geometry, the broadphase and the threads' scratch are not
  /// counted (they do not grow with the bodies, or only at list rebuilds).
  std::size_t memory_bytes() const;
  /// Every contact point of the last step (replaces `out`).
  void contacts(std::vector<ContactRecord>& out) const;
  const StepProfile& profile() const;
  void reset_profile();

  /// The whole state as bytes / back (same build); restore() replaces *this.
  std::vector<std::byte> save() const;
  void restore(std::span<const std::byte> bytes);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace polydem
