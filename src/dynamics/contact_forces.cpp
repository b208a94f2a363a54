// Contact laws: narrowphase per candidate pair, then the force at each point.
//
// Every contact is a set of points, each with a position, a depth, the
// gradient of its depth (ManifoldPoint::direction: the contact normal for a
// vertex or sphere point) and a feature id that finds it again next step.
//
// Normal, elastic: the forces derive from one energy of the point depths.
// Sphere points and clump members are independent springs, E = sum 1/2 kn d_i^2.
// The points of one polyhedron contact share the energy
//   E = 1/2 kn (sum_i d_i^q)^(2/q),   q = 8,
// so F_i = dE/dd_i = kn S^(2/q - 1) d_i^(q - 1) with S = sum d_j^q: kn d for a
// single point, a smooth maximum of the depths for several, and nothing from
// a point at zero depth (it enters and leaves continuously). Each F_i acts
// along its point's depth gradient, so the force and torque are the exact
// gradient of E while the point set stays the same (docs/contact-laws.md says
// what a change of the set costs). Against a wall the energy takes every
// point the manifold kept (or every vertex below a plane), and the four of
// the reduction carry the tangential springs: the choice of four among a
// face's many corners changes with the rounding of the poses, and with it an
// energy of the four alone (docs/dynamics.md, "Contacts").
// Normal, viscous: c_i = w_i c along the contact normal, w_i = F_i / sum F.
// Tangential: the shear displacement u_i per point (LAMMPS-style history),
// rotated into the current tangent plane (projected only where it stands
// less than 1e-4 rad out of it, the lost spring energy booked as slip);
// f_i = -ks_i u_i capped at mu F_n,i;
// ks_i is fixed when the point is born (ks n^(2/q) / n for a polyhedron
// contact of n points, ks for a sphere point). A point that is not found
// again takes its spring energy 1/2 ks_i |u_i|^2 with it, booked as dissipated.
// Volume law: one point at the line of action of F = E'(V) S (the elastic part,
// with its couple, is exactly the energy gradient); the dashpot and the
// tangential spring act at that point.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "world_impl.hpp"

namespace polydem {

namespace {

/// The exponent q of the manifold's shared energy (see the top of the file).
constexpr double kManifoldQ = kManifoldEnergyExponent;

struct Kin {
  Vec3 x, v, w;
};

/// A point found by the narrowphase this step.
using Candidate = LawPoint;

struct LawParams {
  double kn, ks, mu, c;  ///< c: viscous coefficient of the whole contact [N s/m]
  double dt;
};

/// How the points of a contact share its energy.
enum class Sharing { independent, shared };

/// Elastic forces of the points and the stored normal energy (see the top of
/// the file). Points with depth <= 0 carry nothing. `stiffness` is the
/// contact's normal stiffness: the derivative of the total force when every
/// depth grows alike (sum of E's Hessian entries; kn for one point, 4^(2/q) kn
/// for four equal depths), which sets the dashpot.
double elastic_forces(Candidate* cand, int n, double kn, Sharing sharing, double& stiffness) {
  double energy = 0;
  stiffness = kn;
  if (sharing == Sharing::independent || n == 1) {
    for (int i = 0; i < n; ++i) {
      const double d = std::max(cand[i].depth, 0.0);
      cand[i].elastic = kn * d, cand[i].weight = 1;
      energy += 0.5 * kn * d * d;
    }
    return energy;
  }
  double dm = 0;
  for (int i = 0; i < n; ++i) dm = std::max(dm, cand[i].depth);
  if (!(dm > 0)) {
    for (int i = 0; i < n; ++i) cand[i].elastic = 0, cand[i].weight = 0;
    return 0;
  }
  // r_i = d_i / d_max in [0, 1]: S = d_max^q sum r^q, F_i = kn d_max (sum r^q)^(2/q - 1) r_i^(q - 1)
  // (any number of points: cand[i].elastic holds r_i^(q-1) until scaled)
  double sum = 0, sum6 = 0, sum7 = 0;
  for (int i = 0; i < n; ++i) {
    const double r = std::max(cand[i].depth, 0.0) / dm;
    const double r2 = r * r, r4 = r2 * r2;
    cand[i].elastic = r4 * r2 * r;
    sum += r4 * r4, sum6 += r4 * r2, sum7 += cand[i].elastic;
  }
  const double g = std::pow(sum, 2.0 / kManifoldQ - 1.0);
  // sum_ij H_ij / kn = (2 - q) S^(2/q - 2) (sum r^(q-1))^2 + (q - 1) S^(2/q - 1) sum r^(q-2)
  stiffness = kn * ((2 - kManifoldQ) * g / sum * sum7 * sum7 + (kManifoldQ - 1) * g * sum6);
  double total = 0;
  for (int i = 0; i < n; ++i) cand[i].elastic *= kn * dm * g, total += cand[i].elastic;
  for (int i = 0; i < n; ++i) cand[i].weight = total > 0 ? cand[i].elastic / total : 0;
  return 0.5 * kn * dm * dm * g * sum;
}

/// Tangential stiffness of a point born into a contact of `n` points.
double point_ks(double ks, int n, Sharing sharing) {
  if (sharing == Sharing::independent || n <= 1) return ks;
  return ks * std::pow(static_cast<double>(n), 2.0 / kManifoldQ) / n;
}

/// Carries the shear history of the slot's old points to this step's points
/// with the same feature id; a new point gets its stiffness ks_i. Returns the
/// spring energy of the old points not found again (dissipated).
double match_points(PairSlot& s, const Candidate* cand, int n, double ks, Sharing sharing) {
  PointState old[PairSlot::kMaxPoints];
  const int old_count = s.count;
  for (int j = 0; j < old_count; ++j) old[j] = s.points[j];
  bool used[PairSlot::kMaxPoints] = {};
  const double ks_new = point_ks(ks, n, sharing);
  for (int i = 0; i < n; ++i) {
    PointState ps;
    ps.feature = cand[i].feature;
    ps.ks = ks_new;
    for (int j = 0; j < old_count; ++j)
      if (!used[j] && old[j].feature == cand[i].feature) {
        used[j] = true, ps = old[j];
        break;
      }
    s.points[i] = ps;
  }
  double lost = 0;
  for (int j = 0; j < old_count; ++j)
    if (!used[j]) lost += 0.5 * old[j].ks * old[j].shear.squaredNorm();
  s.count = n;
  return lost;
}

/// Normal force (elastic along the depth gradient, dashpot along the normal)
/// of one point; adds it to the slot's totals. Returns the force on b and, in
/// `fn`, its normal component (the friction cap's load).
/// The point's lever arms from the two centres and the velocity of b
/// relative to a there.
struct PointMotion {
  Vec3 ra, rb, vrel;
  PointMotion(const Candidate& c, const Kin& A, const Kin& B)
      : ra(c.pos - A.x), rb(c.pos - B.x), vrel((B.v + B.w.cross(rb)) - (A.v + A.w.cross(ra))) {}
};

[[gnu::always_inline]] inline Vec3 normal_force(PairSlot& s, const Candidate& c, const LawParams& p, const PointMotion& m,
                                                double& fn) {
  const Vec3& n = c.n;
  const double vn = m.vrel.dot(n);  // > 0: separating
  // The dashpot may pull briefly at the end of a contact (the linear
  // spring-dashpot whose closed-form duration and restitution hold).
  const double fd = -c.weight * p.c * vn;
  s.viscous_loss += -fd * vn * p.dt;
  const Vec3 fel = c.elastic * c.dir;
  fn = fel.dot(n) + fd;
  return fel + n * fd;
}

/// Adds force f on b (minus on a) at the point of motion m to the slot's totals.
[[gnu::always_inline]] inline void add_at(PairSlot& s, const PointMotion& m, const Vec3& f) {
  s.force_b += f;
  s.torque_b += m.rb.cross(f);
  s.torque_a -= m.ra.cross(f);
}

/// Tangential spring of point i of slot s, capped at `cap`: returns its force
/// on b and fills result i (normal force `fnv`).
[[gnu::always_inline]] inline Vec3 tangential_force(PairSlot& s, int i, const Candidate& c, const LawParams& p,
                                                   const PointMotion& m, double cap, const Vec3& fnv) {
  const Vec3& n = c.n;
  const Vec3& vrel = m.vrel;
  const double vn = vrel.dot(n);
  PointState& ps = s.points[i];
  Vec3 u = ps.shear;
  const double ks = ps.ks;
  double u0sq = u.squaredNorm();
  if (u0sq > 0) {
    // Into the tangent plane. Where u stands more than 1e-4 rad out of it
    // (the normal turned since the last step), u is rotated (projected, then
    // rescaled to its length); below, it is projected only, as LAMMPS and
    // LIGGGHTS do: its length shrinks by less than 5e-9 of itself, and the
    // spring energy it loses is booked as slip loss (no root, no division).
    const double un = n.dot(u);
    u -= n * un;
    const double u1sq = u.squaredNorm();
    if (un * un > 1e-8 * u0sq) {
      u = u1sq > 0 ? Vec3(u * std::sqrt(u0sq / u1sq)) : Vec3::Zero();
    } else {
      s.friction_loss += 0.5 * ks * (u0sq - u1sq);
      u0sq = u1sq;
    }
  }
  const Vec3 du = p.dt * (vrel - n * vn);  // tangential displacement of b relative to a this step
  const Vec3 f_old = -ks * u;
  u += du;
  Vec3 fs = -ks * u;
  const double msq = fs.squaredNorm();
  bool sliding = false;
  if (msq > cap * cap) {
    // msq > cap^2 >= 0, so |fs| > 0 and ks > 0: the spring is scaled back
    // to the cap, u with it (fs = -ks u).
    const double r = cap / std::sqrt(msq);
    fs *= r;
    u *= r;
    sliding = true;
    // Slip loss = work of the relative motion on the spring (trapezoid) minus
    // the spring energy gained: it closes the energy balance exactly.
    const double work_in = -0.5 * (f_old + fs).dot(du);
    s.friction_loss += work_in - 0.5 * ks * (u.squaredNorm() - u0sq);
  }
  ps.shear = u;
  s.elastic_t += 0.5 * ks * u.squaredNorm();
  PointResult& r = s.result[i];
  r.position = c.pos;
  r.fn = fnv;
  r.ft = fs;
  r.depth = c.depth;
  r.sliding = sliding;
  r.normal = n;
  return fs;
}

}  // namespace

double World::Impl::manifold_stiffness_factor() {
  return std::pow(2.0, 2.0 / kManifoldQ - 1.0) * (kManifoldQ - 1.0);
}

namespace {

/// Clears this step's totals (the points and their history stay).
void clear_totals(PairSlot& s) {
  s.depth = 0;
  s.force_b = s.torque_a = s.torque_b = s.couple = Vec3::Zero();
  s.elastic_n = s.elastic_t = s.friction_loss = s.viscous_loss = 0;
  s.from_cache = s.queried = s.from_hold = false;
}

/// The contact ended: its points' spring energy is dissipated.
void end_contact(PairSlot& s) {
  for (int j = 0; j < s.count; ++j) s.friction_loss += 0.5 * s.points[j].ks * s.points[j].shear.squaredNorm();
  s.count = 0;
}

void restiffen_volume_spring(PairSlot& s, double ks);

/// Applies the law to this step's candidates: elastic forces, history, forces.
/// `all` (na points, or null: the candidates themselves) are the points of
/// the normal law; the candidates (at most four of them, with feature ids)
/// carry the tangential springs, each capped at mu times its share of the
/// contact's normal load.
void apply_law(PairSlot& s, Candidate* cand, int nc, Sharing sharing, const LawParams& lp, const Kin& A,
               const Kin& B, double volume_energy, double volume_ks = 0, Candidate* all = nullptr, int na = 0) {
  if (nc == 0) {
    end_contact(s);
    return;
  }
  if (!all) all = cand, na = nc;
  double en = 0;
  LawParams p = lp;
  if (volume_energy < 0) {
    double k = lp.kn;
    en = elastic_forces(all, na, lp.kn, sharing, k);
    if (k != lp.kn) p.c = lp.c * std::sqrt(k / lp.kn);  // 2 zeta sqrt(m_eff k): the dashpot of the contact's stiffness
  }
  s.friction_loss += match_points(s, cand, nc, lp.ks, sharing);
  if (volume_energy >= 0) restiffen_volume_spring(s, volume_ks);
  if (all == cand) {
    for (int i = 0; i < nc; ++i) {
      const PointMotion m(cand[i], A, B);
      double fn;
      const Vec3 fnv = normal_force(s, cand[i], p, m, fn);
      add_at(s, m, fnv + tangential_force(s, i, cand[i], p, m, p.mu * std::max(fn, 0.0), fnv));
    }
  } else {
    // Each point's normal force counts for the kept point nearest it: the
    // kept points' shares of the load (their friction caps) and of the
    // normal force (their records).
    Vec3 fnv[PairSlot::kMaxPoints];
    double load[PairSlot::kMaxPoints];
    for (int j = 0; j < nc; ++j) fnv[j] = Vec3::Zero(), load[j] = 0;
    for (int i = 0; i < na; ++i) {
      double fn;
      const PointMotion m(all[i], A, B);
      const Vec3 f = normal_force(s, all[i], p, m, fn);
      add_at(s, m, f);
      int near = 0;
      double best = (all[i].pos - cand[0].pos).squaredNorm();
      for (int j = 1; j < nc; ++j) {
        const double d2 = (all[i].pos - cand[j].pos).squaredNorm();
        if (d2 < best) best = d2, near = j;
      }
      fnv[near] += f, load[near] += std::max(fn, 0.0);
    }
    for (int j = 0; j < nc; ++j) {
      const PointMotion m(cand[j], A, B);
      add_at(s, m, tangential_force(s, j, cand[j], p, m, p.mu * load[j], fnv[j]));
    }
  }
  s.elastic_n = volume_energy >= 0 ? volume_energy : en;
}

/// The volume law's single point: its tangential stiffness follows the
/// contact's current normal stiffness, ks = k / kn_ks. A spring found again
/// keeps its force when ks changes (u scaled by ks_old / ks); its stored
/// energy |f|^2 / (2 ks) changes without work, and the change is booked as
/// friction loss (negative while the contact unloads and ks falls), so the
/// energy balance stays closed. Call after match_points.
void restiffen_volume_spring(PairSlot& s, double ks) {
  PointState& ps = s.points[0];
  if (ps.ks > 0 && ks > 0 && ps.ks != ks) {
    const double fsq = ps.ks * ps.ks * ps.shear.squaredNorm();
    s.friction_loss += 0.5 * fsq * (1 / ps.ks - 1 / ks);
    ps.shear *= ps.ks / ks;
  }
  ps.ks = ks;
}

}  // namespace

namespace {

/// The contact table's query for one slot: the law's geometry and settings
/// (set once per step in the thread's scratch, World::Impl::prepare_query),
/// the slot's memory and the stiffness the volume law matches.
ContactQuery& slot_query(ThreadScratch& ts, double kn, PairSlot& s, PersistentManifold* hold) {
  ContactQuery& q = ts.query;
  q.volume.kn = kn;
  q.cache = &s.cache;
  q.hold = hold;
  return q;
}

/// The slot's narrowphase flags and depth from this step's points.
void take_points(PairSlot& s, const ContactPoints& cp) {
  s.queried = cp.queried, s.from_cache = cp.from_cache, s.from_hold = cp.from_hold;
  s.depth = cp.depth;
  if (cp.count > 0) s.normal = cp.point[0].n;
  s.couple = cp.couple;
}

}  // namespace

void World::Impl::update_wall_solids() {
  wall_solids.resize(walls.size());
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const Wall& w = walls[k];
    WallSolid& solid = wall_solids[k];
    solid.centre = w.centre, solid.n = w.normal, solid.u = w.u, solid.v = w.v;
    solid.half_u = w.half_u, solid.half_v = w.half_v, solid.thickness = w.thickness;
    solid.rectangle = w.shape == WallShape::rectangle;
  }
}

void World::Impl::prepare_query(ThreadScratch& ts) const {
  const auto& law = settings.laws;
  ContactQuery& q = ts.query;
  q.geometry = law.law == ContactLaw::volume  ? PointGeometry::overlap
               : law.law == ContactLaw::point ? PointGeometry::witness
                                              : PointGeometry::manifold;
  q.narrowphase = &settings.narrowphase;
  q.manifold = &settings.manifold;
  q.volume.exponent = law.volume_exponent;
  q.volume.reference_area = law.volume_reference_area;
  q.volume.reference_depth = law.volume_reference_depth;
  q.volume.sphere_pair = law.volume_calibration == VolumeCalibration::sphere_pair;
  q.workspace = &ts.contact;
  q.all_points = &ts.law_points;
  q.wall_box = &ts.wall_box;
  ts.material_ks = law.material.kn / law.material.kn_ks;
}

ContactSide World::Impl::contact_side(std::uint32_t body, bool volume) const {
  ContactSide side;
  side.kind = shape_kind[body];
  side.centre = &x[body];
  side.rotation = &rot[body];
  side.radius = radius[body];
  side.scale = scale[body];
  if (side.kind == ShapeKind::polyhedron) {
    side.shape = &body_shape(body);
    if (volume) {
      side.max_face_area = max_face_area[shape_index[body]] * scale[body] * scale[body];
      side.contact_radius = contact_radius_of(body);
    }
  } else if (side.kind == ShapeKind::clump) {
    side.members = &members[shape_index[body]];
    side.member_count = member_count[body];
  }
  return side;
}

namespace {

/// Rolling resistance of a touching sphere pair (WorldSettings::laws.rolling_friction).
void rolling_resistance(const World::Impl& w, PairSlot& s, const LawParams& lp) {
  const auto& law = w.settings.laws;
  const std::uint32_t a = s.a, b = s.b;
  if (law.rolling_friction > 0) {
    const Vec3 n = s.normal;
    Vec3 wr = w.omega[b] - w.omega[a];
    wr -= n * n.dot(wr);
    const double wn = wr.norm();
    if (wn > 0) {
      const double reff = w.radius[a] * w.radius[b] / (w.radius[a] + w.radius[b]);
      const double fn = s.result[0].fn.norm();
      const double ieff = 1.0 / (1.0 / w.inertia[a].minCoeff() + 1.0 / w.inertia[b].minCoeff());
      const double mag = std::min(law.rolling_friction * reff * fn, wn * ieff / lp.dt);
      const Vec3 t = -mag * wr / wn;
      s.torque_b += t;
      s.torque_a -= t;
      s.friction_loss += mag * wn * lp.dt;
    }
  }
}

/// One sphere point (a sphere pair, or a sphere against a wall): apply_law's
/// arithmetic in its order for one independent point of feature 0 (its
/// elastic_forces, match_points, normal_force and tangential_force) without
/// their loops and copies: the same bits, 5 % faster on bench_dynamics'
/// sphere_1thread than calling apply_law. The test
/// Clump.OneMemberClumpsMoveAsTheSpheresOfTheDirectPath holds the two to
/// the same trajectories.
void one_sphere_point(PairSlot& s, Candidate& c, const LawParams& lp, const Kin& A, const Kin& B) {
  s.depth = c.depth;
  s.normal = c.n;
  const double d = std::max(c.depth, 0.0);
  c.elastic = lp.kn * d;
  // match_points for one point of feature 0: an old point (a sphere contact
  // has one, of feature 0) keeps its history, else a fresh spring.
  if (s.count == 0) s.points[0] = PointState{Vec3::Zero(), lp.ks, 0};
  s.count = 1;
  const PointMotion m(c, A, B);
  double fn;
  const Vec3 fnv = normal_force(s, c, lp, m, fn);
  add_at(s, m, fnv + tangential_force(s, 0, c, lp, m, lp.mu * std::max(fn, 0.0), fnv));
  s.elastic_n = 0.5 * lp.kn * d * d;
}

/// A sphere pair: the table's point (sphere_sphere_point), then the law
/// (bench_dynamics' sphere_1thread the faster for the direct path,
/// docs/performance.md).
void sphere_pair(const World::Impl& w, PairSlot& s, const LawParams& lp) {
  const std::uint32_t a = s.a, b = s.b;
  Candidate c;
  if (!sphere_sphere_point(w.x[a], w.radius[a], w.x[b], w.radius[b], 0, c)) {
    end_contact(s);
    return;
  }
  one_sphere_point(s, c, lp, Kin{w.x[a], w.v[a], w.omega[a]}, Kin{w.x[b], w.v[b], w.omega[b]});
  rolling_resistance(w, s, lp);
}

/// A sphere against a wall's solid: wall_contact_points' point, then the law.
void sphere_wall_slot(const World::Impl& w, PairSlot& s, const WallSolid& solid, const Wall& wall,
                      const LawParams& lp) {
  const std::uint32_t b = s.b;
  Candidate c;
  if (!sphere_wall_point(solid, w.x[b], w.radius[b], c)) {
    end_contact(s);
    return;
  }
  one_sphere_point(s, c, lp, Kin{wall.centre, wall.velocity, Vec3::Zero()}, Kin{w.x[b], w.v[b], w.omega[b]});
}

}  // namespace

void World::Impl::compute_pair(PairSlot& s, PersistentManifold* hold_state, ThreadScratch& ts) const {
  const std::uint32_t a = s.a, b = s.b;
  const Vec3 d = x[b] - x[a];
  const double reach = radius[a] + radius[b];
  if (d.squaredNorm() > reach * reach) {
    // A slot that had no point and no query last step is already clear
    // (count 0, zero totals and sums): leave its memory untouched.
    if (s.count != 0 || s.queried) {
      clear_totals(s);
      end_contact(s);
      if (hold_state) hold_state->clear();
    }
    return;
  }
  clear_totals(s);
  const auto& law = settings.laws;
  LawParams lp;
  lp.kn = law.material.kn;
  lp.ks = ts.material_ks;
  lp.mu = law.material.friction;
  lp.dt = dt_used;
  const bool free_a = kind[a] == BodyKind::free || kind[a] == BodyKind::force_driven;
  const bool free_b = kind[b] == BodyKind::free || kind[b] == BodyKind::force_driven;
  const double meff = 1.0 / (free_a && free_b ? inv_mass[a] + inv_mass[b] : free_a ? inv_mass[a] : inv_mass[b]);
  lp.c = 2 * zeta * std::sqrt(meff * lp.kn);
  if (shape_kind[a] == ShapeKind::sphere && shape_kind[b] == ShapeKind::sphere) {
    sphere_pair(*this, s, lp);
    if (s.count == 0 && hold_state) hold_state->clear();
    return;
  }

  ContactQuery& q = slot_query(ts, lp.kn, s, hold_state);
  const bool volume = q.geometry == PointGeometry::overlap;
  ContactPoints cp;
  pair_contact_points(contact_side(a, volume), contact_side(b, volume), q, cp);
  take_points(s, cp);
  double volume_ks = 0;
  if (cp.volume_energy >= 0) {
    lp.c = 2 * zeta * std::sqrt(meff * cp.volume_stiffness);
    volume_ks = cp.volume_stiffness / law.material.kn_ks;
  }
  const Kin A{x[a], v[a], omega[a]}, B{x[b], v[b], omega[b]};
  const int nc = cp.count;
  apply_law(s, cp.point, nc, cp.shared ? Sharing::shared : Sharing::independent, lp, A, B, cp.volume_energy,
            volume_ks);
  if (nc == 0) {
    if (hold_state) hold_state->clear();
    return;
  }
  if (cp.volume_energy >= 0) {
    s.torque_b += s.couple;
    s.torque_a -= s.couple;
  }
}

void World::Impl::compute_wall(PairSlot& s, PersistentManifold* hold_state, ThreadScratch& ts) const {
  const Wall& w = walls[s.a];
  const std::uint32_t b = s.b;
  clear_totals(s);
  const auto& law = settings.laws;
  LawParams lp;
  lp.kn = w.kn > 0 ? w.kn : law.material.kn;
  lp.ks = lp.kn / law.material.kn_ks;
  lp.mu = w.friction;
  lp.dt = dt_used;
  lp.c = 2 * zeta * std::sqrt(lp.kn / inv_mass[b]);
  const WallSolid& solid = wall_solids[s.a];
  if (shape_kind[b] == ShapeKind::sphere) {
    sphere_wall_slot(*this, s, solid, w, lp);
    if (s.count == 0 && hold_state) hold_state->clear();
    return;
  }
  ContactQuery& q = slot_query(ts, lp.kn, s, hold_state);
  ContactPoints cp;
  wall_contact_points(solid, contact_side(b, q.geometry == PointGeometry::overlap), q, cp);
  take_points(s, cp);
  double volume_ks = 0;
  if (cp.volume_energy >= 0) {
    lp.c = 2 * zeta * std::sqrt(cp.volume_stiffness / inv_mass[b]);
    volume_ks = cp.volume_stiffness / law.material.kn_ks;
  }
  const Kin A{w.centre, w.velocity, Vec3::Zero()}, B{x[b], v[b], omega[b]};
  const int nc = cp.count;
  apply_law(s, cp.point, nc, cp.shared ? Sharing::shared : Sharing::independent, lp, A, B, cp.volume_energy,
            volume_ks, cp.all, cp.all_count);
  if (nc > 0 && cp.volume_energy >= 0) s.torque_b += s.couple;
  if (nc == 0 && hold_state) hold_state->clear();
}

}  // namespace polydem
