#pragma once
// Private state of World: structure of arrays for bodies, the persistent
// contact store, walls and the per-thread scratch. Everything here is plain
// copyable data except the scratch holders, which copy as fresh scratch.
#include <cstdint>
#include <memory>
#include <vector>

#include "polydem/contact/broadphase.hpp"
#include "polydem/contact/contact_cache.hpp"
#include "polydem/contact/contact_points.hpp"
#include "polydem/contact/contact_workspace.hpp"
#include "polydem/contact/pair_list.hpp"
#include "polydem/contact/persistent_manifold.hpp"
#include "polydem/dynamics/world.hpp"

namespace polydem {

/// Persistent state of one contact point (carried between steps while the
/// point's feature id is found again).
struct PointState {
  /// Tangential displacement of b relative to a at the point [m], world
  /// frame, in the tangent plane (rotated into it each step): the shear
  /// history, as LAMMPS and LIGGGHTS keep it. The spring force on b is -ks u.
  Vec3 shear = Vec3::Zero();
  double ks = 0;               ///< the point's tangential stiffness [N/m], fixed while the point lives
  std::uint64_t feature = 0;   ///< feature id (manifold ids, vertex, clump member pair)
};

/// This step's result at one contact point.
struct PointResult {
  Vec3 position = Vec3::Zero();
  Vec3 fn = Vec3::Zero();  ///< normal (elastic along the depth gradient + dashpot) force on b
  Vec3 ft = Vec3::Zero();  ///< tangential spring force on b
  Vec3 normal = Vec3::UnitZ();
  double depth = 0;
  bool sliding = false;
};

/// One candidate pair (body-body, or wall-body) of the Verlet list, with
/// its persistent memory and this step's forces (904 bytes; a held manifold,
/// when holding is on, lives beside it in World::Impl::slot_holds).
struct PairSlot {
  static constexpr int kMaxPoints = 4;
  // What the per-step scans (reduction, limits) read comes first: one or two
  // cache lines per slot instead of one at each end of it.
  std::uint32_t a = 0, b = 0;  ///< bodies (a < b); for wall slots a = wall, b = body
  int count = 0;               ///< active points (this step)
  bool from_cache = false, queried = false;
  bool from_hold = false;  ///< this step's points came from the held manifold (no query)
  double depth = 0;             ///< contact depth [m]
  // totals of this step: force on b, torques on a and b about their centres
  Vec3 force_b = Vec3::Zero(), torque_a = Vec3::Zero(), torque_b = Vec3::Zero();
  double elastic_n = 0, elastic_t = 0, friction_loss = 0, viscous_loss = 0;
  Vec3 normal = Vec3::UnitZ();  ///< from a to b (walls: from the body into the wall)
  Vec3 couple = Vec3::Zero();      ///< volume law: pure couple on b (included in torque_b; a gets -couple)
  // The points next (a sphere pair reads only the first of each), the
  // narrowphase's memory, which sphere pairs never touch, last: 4.84 -> 5.13e6
  // sphere particle-steps per CPU second against the cache before the points.
  PointState points[kMaxPoints];
  PointResult result[kMaxPoints];
  ContactCache cache;
};

/// Thread scratch that copies as fresh scratch (it carries no state).
template <class T>
struct Scratch {
  std::unique_ptr<T> p = std::make_unique<T>();
  Scratch() = default;
  Scratch(const Scratch&) : p(std::make_unique<T>()) {}
  Scratch& operator=(const Scratch&) { return *this; }
  Scratch(Scratch&&) noexcept = default;
  Scratch& operator=(Scratch&&) noexcept = default;
};

struct BroadphaseHolder {
  std::unique_ptr<Broadphase> bp;
  BroadphaseHolder() = default;
  BroadphaseHolder(const BroadphaseHolder&) {}
  BroadphaseHolder& operator=(const BroadphaseHolder&) { bp.reset(); return *this; }
  BroadphaseHolder(BroadphaseHolder&&) noexcept = default;
  BroadphaseHolder& operator=(BroadphaseHolder&&) noexcept = default;
};

/// A point the contact law acts at (contact_points.hpp).
using LawPoint = ContactPoint;

struct ThreadScratch {
  ContactWorkspace contact;
  /// Every point of a manifold contact (the normal law's points; the slot
  /// keeps four of them with tangential history).
  std::vector<LawPoint> law_points;
  /// A rectangle wall's box solid for one wall-body evaluation (8 vertices,
  /// faces -x, +x, -y, +y, -z, +z; +z is the wall's face): its extents are
  /// set per evaluation, its topology never changes.
  ConvexShape wall_box = wall_box_shape();
  /// The contact table's query (World::Impl::prepare_query, then per slot).
  ContactQuery query;
  double material_ks = 0;  ///< kn / kn_ks of the material (World::Impl::prepare_query)
};

struct World::Impl {
  WorldSettings settings;

  // shapes
  std::vector<ConvexShape> shapes;         ///< pool, unscaled
  std::vector<ConvexShape> scaled_shapes;  ///< per body (empty unless scaled polyhedron)
  std::vector<double> max_face_area;       ///< per pool shape, unscaled [m^2] (volume law reference)
  /// Per pool shape, unscaled [m^2]: L^2 = max |r x n|^2 over surface points
  /// and their normals (time_step.hpp), by shape_lever_arm2().
  std::vector<double> lever_arm2;
  /// per pool shape, unscaled [m] (volume law calibration, polydem::contact_radius);
  /// filled while the law is the volume law, else empty
  std::vector<double> contact_radius;
  void update_contact_radii();
  /// A body's scaled contact radius (0 when the calibration does not use them).
  double contact_radius_of(std::uint32_t body) const {
    return shape_index[body] < contact_radius.size() ? contact_radius[shape_index[body]] * scale[body] : 0.0;
  }
  std::vector<ClumpMember> members;        ///< clump member pool (unscaled)

  // bodies (structure of arrays)
  std::vector<BodyKind> kind;
  std::vector<ShapeKind> shape_kind;
  std::vector<std::uint32_t> shape_index;   ///< pool shape id or first clump member
  std::vector<std::uint32_t> member_count;  ///< clumps
  std::vector<double> radius0;              ///< unscaled bounding radius (spheres: the radius)
  std::vector<double> scale;
  std::vector<double> mass0;
  std::vector<Vec3> inertia0;
  std::vector<std::uint8_t> isotropic;      ///< equal principal moments: p holds (0, L_world)
  std::vector<Vec3> x, v;
  std::vector<Quat4> q, p;
  std::vector<Mat3> rot;                    ///< cached rotation of q
  std::vector<Vec3> omega;                  ///< world angular velocity (cached)
  std::vector<Vec3> force, torque;          ///< last evaluation (contacts + gravity + applied + damping)
  std::vector<Vec3> contact_force;          ///< contacts only (for the unbalanced ratio)
  std::vector<Vec3> applied_force, applied_torque;
  std::vector<double> radius;               ///< scaled bounding radius (broadphase input)
  std::vector<double> inv_mass;             ///< scaled
  std::vector<Vec3> inertia;                ///< scaled

  // walls
  std::vector<Wall> walls;
  /// The walls as the contact table's solids (update_wall_solids(), each force evaluation).
  std::vector<WallSolid> wall_solids;
  void update_wall_solids();

  // Verlet list
  std::vector<BodyPair> pairs;        ///< body-body candidates
  std::vector<PairSlot> slots;        ///< aligned with pairs
  std::vector<PairSlot> wall_slots;   ///< (wall, body) candidates, sorted
  /// Each slot's held manifold (persistent_manifold.hpp), aligned with slots
  /// and wall_slots while ManifoldSettings::hold_fraction > 0, else empty: the
  /// ~500 bytes of a hold are not walked with the slots of the exact path.
  std::vector<PersistentManifold> slot_holds, wall_slot_holds;
  std::vector<Vec3> x_ref;            ///< positions at the last rebuild
  std::vector<double> r_ref;
  std::vector<Vec3> wall_ref;
  bool list_valid = false;
  /// First slot over the overlap limit found by this step's reduction
  /// (-1: none; wall slots follow the body slots), for check_limits().
  std::int64_t overlap_violation = -1;
  bool forces_valid = false;
  double skin_used = 0;

  // clock and sums
  double time = 0;
  std::int64_t steps = 0;
  double dt_used = 0;
  double zeta = 0;  ///< viscous damping ratio of this step
  EnergyTerms energy;                ///< dissipation and work sums, reference
  std::vector<Vec3> wall_force_prev; ///< for trapezoidal wall work
  std::vector<Vec3> wall_disp;       ///< wall displacement since the last force evaluation
  std::vector<Vec3> driven_force_prev;  ///< per body (driven ones) for trapezoidal work
  std::vector<Vec3> driven_disp;
  StepProfile profile;

  BroadphaseHolder broadphase;
  std::vector<Scratch<ThreadScratch>> scratch;  ///< one per thread slot

  // --- internals (world_step.cpp, contact_forces.cpp) ---
  void refresh_scaled(std::uint32_t body);
  void refresh_cache(std::uint32_t body);
  const ConvexShape& body_shape(std::uint32_t body) const {
    return scaled_shapes[body].vertices.empty() ? shapes[shape_index[body]] : scaled_shapes[body];
  }
  double skin() const;
  double dt() const;
  void rebuild_list();
  bool list_expired() const;
  void evaluate_forces();
  /// The law on one candidate slot; `hold`: its held manifold (null while
  /// holding is off).
  void compute_pair(PairSlot& s, PersistentManifold* hold, ThreadScratch& ts) const;
  void compute_wall(PairSlot& s, PersistentManifold* hold, ThreadScratch& ts) const;
  /// Sets the thread's contact query from the settings (once per force evaluation).
  void prepare_query(ThreadScratch& ts) const;
  /// A body as the contact table sees it (`volume`: with the volume law's inputs).
  ContactSide contact_side(std::uint32_t body, bool volume) const;
  void integrate_first_half(double h);
  void integrate_second_half(double h);
  void check_limits() const;
  TimeStepEstimate estimate() const;
  /// The manifold law's largest stiffness in the point depths over kn:
  /// 2^(2/q - 1) (q - 1) for the shared energy of contact_forces.cpp (q = 8).
  static double manifold_stiffness_factor();
  /// The stiffest normal spring a contact can have [N/m]: kn, the walls' kn,
  /// and for the volume law with a user reference area its flat-contact
  /// stiffness kn (A_max / A_ref)^2. The time-step bound's stiffness (the
  /// place to change when a law's stiffness changes).
  double max_contact_stiffness() const;
};

/// max over vertices v of |v|^2 - min over faces f at v of (n_f . v)^2 [m^2]
/// (time_step.hpp): the largest |r x n|^2 of a contact on the shape.
double shape_lever_arm2(const ConvexShape& shape);

}  // namespace polydem
