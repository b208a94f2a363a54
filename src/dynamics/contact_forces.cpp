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
// rotated into the current tangent plane; f_i = -ks_i u_i capped at mu F_n,i;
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

#include "polydem/contact/point_reduction.hpp"
#include "polydem/contact/sphere_contacts.hpp"
#include "polydem/contact/volume_law.hpp"
#include "polydem/contact/wall_contact.hpp"
#include "world_impl.hpp"

namespace polydem {

ConvexShape ThreadScratch::unit_box() {
  ConvexShape b;
  for (int i = 0; i < 8; ++i) b.vertices.emplace_back(i & 1 ? 1.0 : -1.0, i & 2 ? 1.0 : -1.0, i & 4 ? 1.0 : -1.0);
  const std::uint32_t faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  b.face_offsets = {0};
  for (const auto& f : faces) {
    for (std::uint32_t v : f) b.face_vertices.push_back(v);
    b.face_offsets.push_back(static_cast<std::uint32_t>(b.face_vertices.size()));
  }
  b.finalize();
  return b;
}

namespace {

/// The exponent q of the manifold's shared energy (see the top of the file).
constexpr double kManifoldQ = 8;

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
Vec3 apply_normal(PairSlot& s, const Candidate& c, const LawParams& p, const Kin& A, const Kin& B, double& fn) {
  const Vec3& n = c.n;
  const Vec3 ra = c.pos - A.x, rb = c.pos - B.x;
  const Vec3 vrel = (B.v + B.w.cross(rb)) - (A.v + A.w.cross(ra));
  const double vn = vrel.dot(n);  // > 0: separating
  // The dashpot may pull briefly at the end of a contact (the linear
  // spring-dashpot whose closed-form duration and restitution hold).
  const double fd = -c.weight * p.c * vn;
  s.viscous_loss += -fd * vn * p.dt;
  const Vec3 fel = c.elastic * c.dir;
  fn = fel.dot(n) + fd;
  const Vec3 f = fel + n * fd;
  s.force_b += f;
  s.torque_b += rb.cross(f);
  s.torque_a -= ra.cross(f);
  return f;
}

/// Tangential spring of point i of slot s, capped at `cap`; adds its force to
/// the slot's totals and fills result i (normal force `fnv`).
void apply_tangential(PairSlot& s, int i, const Candidate& c, const LawParams& p, const Kin& A, const Kin& B,
                      double cap, const Vec3& fnv) {
  const Vec3& n = c.n;
  const Vec3 ra = c.pos - A.x, rb = c.pos - B.x;
  const Vec3 vrel = (B.v + B.w.cross(rb)) - (A.v + A.w.cross(ra));
  const double vn = vrel.dot(n);
  PointState& ps = s.points[i];
  Vec3 u = ps.shear;
  const double u0sq = u.squaredNorm();
  if (u0sq > 0) {
    u -= n * n.dot(u);
    const double u1sq = u.squaredNorm();
    u = u1sq > 0 ? Vec3(u * std::sqrt(u0sq / u1sq)) : Vec3::Zero();
  }
  const double ks = ps.ks;
  const Vec3 du = p.dt * (vrel - n * vn);  // tangential displacement of b relative to a this step
  const Vec3 f_old = -ks * u;
  u += du;
  Vec3 fs = -ks * u;
  const double msq = fs.squaredNorm();
  bool sliding = false;
  if (msq > cap * cap) {
    const double m = std::sqrt(msq);
    fs = m > 0 ? Vec3(fs * (cap / m)) : Vec3::Zero();
    u = ks > 0 ? Vec3(-fs / ks) : Vec3::Zero();
    sliding = true;
    // Slip loss = work of the relative motion on the spring (trapezoid) minus
    // the spring energy gained: it closes the energy balance exactly.
    const double work_in = -0.5 * (f_old + fs).dot(du);
    s.friction_loss += work_in - 0.5 * ks * (u.squaredNorm() - u0sq);
  }
  ps.shear = u;
  s.elastic_t += 0.5 * ks * u.squaredNorm();
  s.force_b += fs;
  s.torque_b += rb.cross(fs);
  s.torque_a -= ra.cross(fs);
  PointResult& r = s.result[i];
  r.position = c.pos;
  r.fn = fnv;
  r.ft = fs;
  r.depth = c.depth;
  r.sliding = sliding;
  r.normal = n;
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
    p.c = lp.c * std::sqrt(k / lp.kn);  // 2 zeta sqrt(m_eff k): the dashpot of the contact's stiffness
  }
  s.friction_loss += match_points(s, cand, nc, lp.ks, sharing);
  if (volume_energy >= 0) restiffen_volume_spring(s, volume_ks);
  if (all == cand) {
    for (int i = 0; i < nc; ++i) {
      double fn;
      const Vec3 fnv = apply_normal(s, cand[i], p, A, B, fn);
      apply_tangential(s, i, cand[i], p, A, B, p.mu * std::max(fn, 0.0), fnv);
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
      const Vec3 f = apply_normal(s, all[i], p, A, B, fn);
      int near = 0;
      double best = (all[i].pos - cand[0].pos).squaredNorm();
      for (int j = 1; j < nc; ++j) {
        const double d2 = (all[i].pos - cand[j].pos).squaredNorm();
        if (d2 < best) best = d2, near = j;
      }
      fnv[near] += f, load[near] += std::max(fn, 0.0);
    }
    for (int j = 0; j < nc; ++j) apply_tangential(s, j, cand[j], p, A, B, p.mu * load[j], fnv[j]);
  }
  s.elastic_n = volume_energy >= 0 ? volume_energy : en;
}

/// Keeps the deepest kMaxPoints of a growing candidate list (clump members).
void add_deepest(Candidate* cand, int& nc, const Candidate& c) {
  if (nc < PairSlot::kMaxPoints) {
    cand[nc++] = c;
    return;
  }
  int shallow = 0;
  for (int i = 1; i < nc; ++i) if (cand[i].depth < cand[shallow].depth) shallow = i;
  if (cand[shallow].depth < c.depth) cand[shallow] = c;
}

/// The pair's volume law (see LawSettings): with a user reference area, a
/// flat face of that area (VolumeLaw::matching); else by volume_calibration,
/// the smaller largest face `area_ref` or the equivalent sphere pair of the
/// contact radii rc1, rc2 (rc2 = infinity for a wall), at d_ref (default 1 %
/// of the smaller bounding radius r_min).
VolumeLaw pair_volume_law(const LawSettings& law, double kn, double area_ref, double rc1, double rc2, double r_min) {
  const double d = law.volume_reference_depth > 0 ? law.volume_reference_depth : 0.01 * r_min;
  if (law.volume_reference_area > 0) return VolumeLaw::matching(kn, law.volume_reference_area, law.volume_exponent, d);
  if (law.volume_calibration == VolumeCalibration::sphere_pair)
    return VolumeLaw::matching_spheres(kn, rc1, rc2, d, law.volume_exponent);
  return VolumeLaw::matching(kn, area_ref, law.volume_exponent, d);
}
/// The contact's normal stiffness at fixed S, (p - 1) c V^(p-2) |S|^2: a flat
/// contact's dF/dd (VolumeLaw::stiffness); the dashpot and the tangential
/// spring use it. p = 1 has none (a flat contact's force c A does not change
/// with depth): then the secant stiffness |F| / depth.
double flat_stiffness(const VolumeLaw& vl, const VolumeContact& vc, double depth) {
  const double k = vl.stiffness(vc.volume, vc.area);
  return k > 0 ? k : vc.force.norm() / depth;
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

/// A manifold's points for the law: the four kept ones with positive depth
/// as candidates (tangential history; no point below the reference face: the
/// contact's witness point). With `ts`, a clipped manifold's every kept point
/// with positive depth too, in ts->law_points (*all, *na: the normal law's
/// points, see World::Impl::compute_wall).
void take_manifold(const ContactManifold& man, const ConvexContact& cc, double depth, Candidate* cand, int& nc,
                   ThreadScratch* ts = nullptr, Candidate** all = nullptr, int* na = nullptr) {
  const Candidate single{0.5 * (cc.point_a + cc.point_b), cc.normal, cc.normal, depth, 0, 1, kSingleFeature};
  for (int i = 0; i < man.count; ++i) {
    const ManifoldPoint& mp = man.points[i];
    if (mp.depth > 0) cand[nc++] = {mp.position, man.reference_normal, mp.direction, mp.depth, 0, 1, mp.feature};
  }
  if (nc == 0) {
    cand[nc++] = single;
    return;
  }
  if (ts && man.clipped && man.kept > nc) {
    std::vector<Candidate>& pts = ts->law_points;
    pts.clear();
    for (int i = 0; i < man.kept; ++i) {
      const ManifoldPoint& mp = ts->contact.manifold_points[static_cast<std::size_t>(i)];
      if (mp.depth > 0) pts.push_back({mp.position, man.reference_normal, mp.direction, mp.depth, 0, 1, mp.feature});
    }
    *all = pts.data(), *na = static_cast<int>(pts.size());
  }
  if (!man.clipped) return;
  // A clip whose energy depth, the smooth maximum (sum d_i^q)^(1/q) of its
  // points, is below the contact's depth has missed the deepest feature (the
  // normal lies in an edge's normal cone within the alignment of a face, and
  // the other body's deepest vertex is beyond that face's sides): the single
  // point takes over. Its energy 1/2 kn d^2 equals the clip's where the two
  // meet, so the switch is continuous in energy (1e-6: the clip and the
  // narrowphase agree on one vertex's depth only to their rounding).
  const Candidate* ep = all && *all ? *all : cand;
  const int en = all && *all ? *na : nc;
  double dm = 0, sum = 0;
  for (int i = 0; i < en; ++i) dm = std::max(dm, ep[i].depth);
  for (int i = 0; i < en; ++i) {
    const double r = ep[i].depth / dm, r2 = r * r, r4 = r2 * r2;
    sum += r4 * r4;  // r^q, q = 8
  }
  if (dm * std::sqrt(std::sqrt(std::sqrt(sum))) >= (1 - 1e-6) * depth) return;
  nc = 0;
  cand[nc++] = single;
  if (all) *all = nullptr, *na = 0;
}

/// The slot's held manifold at poses pa, pb (persistent_manifold.hpp) as the
/// law's candidates, its points with positive depth; false (nothing taken)
/// when no clip is held, the motion since it exceeds its tolerance, a vertex
/// of `incident` (the incident body's shape; null: not checked) is deeper
/// than the held points or no point is below the reference face: then the
/// caller queries and clips.
bool take_held(PairSlot& s, PersistentManifold& hold, const ConvexShape* incident, const Pose& pa, const Pose& pb,
               double scale_a, double scale_b, double reach_b, Candidate* cand, int& nc, double& depth) {
  ContactManifold man;
  if (!update_held_manifold(hold, incident, pa, pb, scale_a, scale_b, reach_b, man)) return false;
  for (int i = 0; i < man.count; ++i) {
    const ManifoldPoint& mp = man.points[i];
    if (mp.depth > 0) {
      cand[nc++] = {mp.position, man.reference_normal, mp.direction, mp.depth, 0, 1, mp.feature};
      depth = std::max(depth, mp.depth);
    }
  }
  s.from_hold = nc > 0;
  return s.from_hold;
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
  lp.ks = lp.kn / law.material.kn_ks;
  lp.mu = law.material.friction;
  lp.dt = dt_used;
  const bool free_a = kind[a] == BodyKind::free || kind[a] == BodyKind::force_driven;
  const bool free_b = kind[b] == BodyKind::free || kind[b] == BodyKind::force_driven;
  const double ma = 1.0 / inv_mass[a], mb = 1.0 / inv_mass[b];
  const double meff = free_a && free_b ? ma * mb / (ma + mb) : free_a ? ma : mb;
  lp.c = 2 * zeta * std::sqrt(meff * lp.kn);

  Candidate cand[PairSlot::kMaxPoints];
  int nc = 0;
  double contact_depth = 0;
  Sharing sharing = Sharing::independent;
  const ShapeKind ka = shape_kind[a], kb = shape_kind[b];

  auto add_sphere_contact = [&](const SphereContact& sc, std::uint64_t feature) {
    if (sc.distance >= 0) return;
    const double dep = -sc.distance;
    add_deepest(cand, nc, {0.5 * (sc.point_a + sc.point_b), sc.normal, sc.normal, dep, 0, 1, feature});
    contact_depth = std::max(contact_depth, dep);
  };
  auto member_centre = [&](std::uint32_t body, std::uint32_t k) {
    return Vec3(x[body] + rot[body] * (members[shape_index[body] + k].centre * scale[body]));
  };
  auto member_radius = [&](std::uint32_t body, std::uint32_t k) { return members[shape_index[body] + k].radius * scale[body]; };
  // Spheres of body `body` as (centre, radius) list.
  auto sphere_count = [&](std::uint32_t body) -> std::uint32_t {
    return shape_kind[body] == ShapeKind::clump ? member_count[body] : 1;
  };
  auto sphere_at = [&](std::uint32_t body, std::uint32_t k, Vec3& c, double& r) {
    if (shape_kind[body] == ShapeKind::clump) c = member_centre(body, k), r = member_radius(body, k);
    else c = x[body], r = radius[body];
  };

  double volume_energy = -1;  // >= 0: the volume law's stored energy replaces the points' energy
  double volume_ks = 0;
  if (ka == ShapeKind::polyhedron && kb == ShapeKind::polyhedron) {
    const ConvexShape& sa = body_shape(a);
    const ConvexShape& sb = body_shape(b);
    const Pose pa{rot[a], x[a]}, pb{rot[b], x[b]};
    // A held manifold (persistent_manifold.hpp) while the bodies have barely
    // moved since its clip: no query, no clip.
    const double hold = hold_state ? settings.manifold.hold_fraction : 0;  // of the depth at the query
    bool held = law.law == ContactLaw::manifold && hold > 0 &&
                take_held(s, *hold_state, hold_state->reference_on_a ? &sb : &sa, pa, pb, scale[a], scale[b],
                          radius[b], cand, nc, contact_depth);
    // a held single point: the cached feature's depth, without the certificate
    ConvexContact fc;
    if (!held && law.law == ContactLaw::manifold && hold > 0 &&
        single_held_within(*hold_state, pa, pb, scale[a], scale[b], radius[b]) &&
        feature_contact(sa, pa, sb, pb, s.cache, fc, settings.narrowphase) && fc.distance < 0) {
      contact_depth = -fc.distance;
      cand[nc++] = {0.5 * (fc.point_a + fc.point_b), fc.normal, fc.normal, contact_depth, 0, 1, kSingleFeature};
      held = s.from_hold = true;
    }
    if (held) sharing = Sharing::shared;
    const ConvexContact cc = held ? ConvexContact{} : collide(sa, pa, sb, pb, s.cache, ts.contact, settings.narrowphase);
    if (!held) {
      s.queried = true, s.from_cache = cc.from_cache;
      if (hold_state) hold_state->clear();
    }
    const bool overlapping = cc.status == ContactStatus::penetrating || cc.status == ContactStatus::failed;
    if (!held && overlapping && cc.distance < 0) {
      contact_depth = -cc.distance;
      if (law.law == ContactLaw::volume) {
        // GJK/EPA (warm) only decides whether the exact overlap is worth computing.
        const double area_ref = std::min(max_face_area[shape_index[a]] * scale[a] * scale[a],
                                         max_face_area[shape_index[b]] * scale[b] * scale[b]);
        const VolumeLaw vl = pair_volume_law(law, lp.kn, area_ref, contact_radius_of(a), contact_radius_of(b),
                                             std::min(radius[a], radius[b]));
        const VolumeContact vc = volume_contact(sa, pa, sb, pb, vl, ts.contact);
        if (vc.active && vc.area > 0) {
          const double k = flat_stiffness(vl, vc, contact_depth);
          lp.c = 2 * zeta * std::sqrt(meff * k);
          volume_ks = k / law.material.kn_ks;
          cand[nc++] = {vc.point, vc.normal, vc.normal, contact_depth, vc.force.norm(), 1.0, kSingleFeature};
          volume_energy = vc.energy;
          s.couple = vc.couple;
        }
      } else if (law.law == ContactLaw::point) {
        cand[nc++] = {0.5 * (cc.point_a + cc.point_b), cc.normal, cc.normal, contact_depth, 0, 1, kSingleFeature};
      } else {
        const ContactManifold man = contact_manifold(sa, pa, sb, pb, cc, s.cache, ts.contact, settings.manifold);
        sharing = Sharing::shared;
        take_manifold(man, cc, contact_depth, cand, nc);
        if (hold > 0 && nc > 0 && cand[0].feature != kSingleFeature)
          hold_manifold(man, sa, pa, sb, pb, pa, scale[a], scale[b], hold * contact_depth, *hold_state);
        else if (hold > 0 && nc == 1 && cc.from_cache)  // its feature certified this step
          hold_single(pa, pb, scale[a], scale[b], hold * contact_depth, *hold_state);
      }
    }
  } else if (ka == ShapeKind::polyhedron || kb == ShapeKind::polyhedron) {
    const bool poly_a = ka == ShapeKind::polyhedron;
    const std::uint32_t pb = poly_a ? a : b, sbody = poly_a ? b : a;
    const ConvexShape& shp = body_shape(pb);
    const Pose pose{rot[pb], x[pb]};
    for (std::uint32_t k = 0; k < sphere_count(sbody); ++k) {
      Vec3 c;
      double r;
      sphere_at(sbody, k, c, r);
      if ((c - x[pb]).squaredNorm() > (r + radius[pb]) * (r + radius[pb])) continue;
      SphereContact sc = polyhedron_sphere(shp, pose, c, r);
      if (!poly_a) sc.normal = -sc.normal, std::swap(sc.point_a, sc.point_b);
      add_sphere_contact(sc, k);
    }
  } else {
    // Sphere and clump pairs. Only a member that reaches the other body's
    // bounding sphere can touch one of its members: farther than r_i + R from
    // the other's centre means farther than r_i + r_j from every member j
    // (the margin covers the rounding of R). The members that remain keep
    // their order, so the contacts are those of the all-pairs loop.
    constexpr std::uint32_t kMaxMembers = 256;  // larger clumps take the all-pairs loop
    struct Near {
      std::array<Vec3, kMaxMembers> centre;
      std::array<double, kMaxMembers> radius;
      std::array<std::uint32_t, kMaxMembers> index;
      std::uint32_t count = 0;
    };
    const auto near = [&](std::uint32_t body, std::uint32_t other, Near& out) {
      out.count = 0;
      const std::uint32_t n = sphere_count(body);
      const bool filter = n > 1;
      for (std::uint32_t k = 0; k < n; ++k) {
        Vec3 c;
        double r;
        sphere_at(body, k, c, r);
        const double reach = (r + radius[other]) * (1 + 1e-9);
        if (filter && (c - x[other]).squaredNorm() > reach * reach) continue;
        out.centre[out.count] = c, out.radius[out.count] = r, out.index[out.count] = k;
        ++out.count;
      }
    };
    if (sphere_count(a) <= kMaxMembers && sphere_count(b) <= kMaxMembers) {
      Near na, nb;  // on the stack: ~18 kB
      near(a, b, na);
      near(b, a, nb);
      for (std::uint32_t i = 0; i < na.count; ++i)
        for (std::uint32_t j = 0; j < nb.count; ++j)
          add_sphere_contact(sphere_sphere(na.centre[i], na.radius[i], nb.centre[j], nb.radius[j]),
                             na.index[i] * 65536u + nb.index[j]);
    } else {
      const std::uint32_t na = sphere_count(a), nb = sphere_count(b);
      for (std::uint32_t i = 0; i < na; ++i) {
        Vec3 ca;
        double ra;
        sphere_at(a, i, ca, ra);
        for (std::uint32_t j = 0; j < nb; ++j) {
          Vec3 cb;
          double rb;
          sphere_at(b, j, cb, rb);
          add_sphere_contact(sphere_sphere(ca, ra, cb, rb), i * 65536u + j);
        }
      }
    }
  }

  s.depth = contact_depth;
  if (nc > 0) s.normal = cand[0].n;
  const Kin A{x[a], v[a], omega[a]}, B{x[b], v[b], omega[b]};
  apply_law(s, cand, nc, sharing, lp, A, B, volume_energy, volume_ks);
  if (nc == 0) {
    if (hold_state) hold_state->clear();
    return;
  }
  if (volume_energy >= 0) {
    s.torque_b += s.couple;
    s.torque_a -= s.couple;
  }
  // Rolling resistance (sphere pairs only).
  if (law.rolling_friction > 0 && ka == ShapeKind::sphere && kb == ShapeKind::sphere) {
    const Vec3 n = s.normal;
    Vec3 wr = omega[b] - omega[a];
    wr -= n * n.dot(wr);
    const double wn = wr.norm();
    if (wn > 0) {
      const double reff = radius[a] * radius[b] / (radius[a] + radius[b]);
      const double fn = s.result[0].fn.norm();
      const double ieff = 1.0 / (1.0 / inertia[a].minCoeff() + 1.0 / inertia[b].minCoeff());
      const double mag = std::min(law.rolling_friction * reff * fn, wn * ieff / lp.dt);
      const Vec3 t = -mag * wr / wn;
      s.torque_b += t;
      s.torque_a -= t;
      s.friction_loss += mag * wn * lp.dt;
    }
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
  const Vec3& n = w.normal;  // from the wall (a) into the free space, towards the body (b)
  const double h = n.dot(x[b] - w.centre);
  const bool rect = w.shape == WallShape::rectangle;
  const Kin A{w.centre, w.velocity, Vec3::Zero()}, B{x[b], v[b], omega[b]};
  Candidate cand[PairSlot::kMaxPoints];
  int nc = 0;
  Candidate* all = nullptr;  // the normal law's points when they are more than the candidates
  int na = 0;
  double contact_depth = 0;
  double volume_energy = -1, volume_ks = 0;
  Sharing sharing = Sharing::independent;
  auto finish = [&] {
    s.depth = contact_depth;
    if (nc > 0) s.normal = cand[0].n;
    apply_law(s, cand, nc, sharing, lp, A, B, volume_energy, volume_ks, all, na);
    if (nc > 0 && volume_energy >= 0) s.torque_b += s.couple;
    if (nc == 0 && hold_state) hold_state->clear();
  };
  if (h > radius[b]) {  // beyond the wall's face plane, for every solid
    finish();
    return;
  }
  // The rectangle's box solid in wall coordinates (u, v, n; origin at the
  // rectangle's centre): [-hu, hu] x [-hv, hv] x [-t, 0]. For a body of
  // bounding radius R at (cu, cv, h), only the part within R of its centre
  // matters: the box is cut to the window [c - R - margin, c + R + margin] in
  // u and v, whose cut faces the body cannot reach, and whose real edges are
  // the rectangle's.
  const double rb_ = radius[b];
  const double thick = w.thickness > 0 ? w.thickness : 4 * rb_;
  const Vec3 rel = x[b] - w.centre;
  const double cu = rel.dot(w.u), cv = rel.dot(w.v);
  const double margin = 0.5 * rb_;
  // A body whose bounding sphere lies over the rectangle, inside its edges,
  // can meet only its face: the half-space of the face is then the box solid
  // exactly, and the polyhedron meets it as it meets a plane wall (every
  // vertex below the face, no clip whose faces change; below). The box
  // solid's clip serves only within R of the edges. (The tighter test of the
  // sphere's cap below the face's plane switches between the two as the
  // depth changes: on tiny.toml, six seeds at 100 kPa, its energy errors
  // were twice the bounding sphere's.)
  const bool over_face = rect && std::abs(cu) + rb_ <= w.half_u && std::abs(cv) + rb_ <= w.half_v;
  // A polyhedron against the face's plane (a plane wall, or a rectangle over
  // its face): nothing is held, and its lowest vertex, by hill climbing from
  // last step's (kept in hint_b over a rectangle, where the box query keeps the
  // body's), decides whether it reaches the plane before anything else is
  // computed.
  auto lowest_vertex = [&](const ConvexShape& shp) {
    if (hold_state) hold_state->clear();
    std::uint32_t& hint = rect ? s.cache.hint_b : s.cache.hint_a;
    hint = shp.support(-(rot[b].transpose() * n), hint < shp.vertex_count() ? hint : 0);
    return hint;
  };
  const double u0 = std::max(-w.half_u, cu - rb_ - margin), u1 = std::min(w.half_u, cu + rb_ + margin);
  const double v0 = std::max(-w.half_v, cv - rb_ - margin), v1 = std::min(w.half_v, cv + rb_ + margin);
  if (rect && (u0 >= u1 || v0 >= v1 || h < -thick - rb_)) {
    finish();
    return;
  }
  Mat3 wall_rot;
  wall_rot.col(0) = w.u, wall_rot.col(1) = w.v, wall_rot.col(2) = n;
  const Vec3 half(0.5 * (u1 - u0), 0.5 * (v1 - v0), 0.5 * thick);
  const Pose box_pose{wall_rot, w.centre + 0.5 * (u0 + u1) * w.u + 0.5 * (v0 + v1) * w.v - half.z() * n};
  auto sphere_wall = [&](const Vec3& c, double r, std::uint64_t feature) {
    Vec3 nn = n;
    double dep;
    Vec3 q;  // the solid's point nearest c (its surface point where c is inside)
    if (rect) {
      // closest point of the whole box [-hu, hu] x [-hv, hv] x [-t, 0]
      const Vec3 rr = c - w.centre;
      const Vec3 lc(rr.dot(w.u), rr.dot(w.v), rr.dot(n));
      const Vec3 lo(-w.half_u, -w.half_v, -thick), hi(w.half_u, w.half_v, 0);
      const Vec3 cl = lc.cwiseMax(lo).cwiseMin(hi);
      if (cl != lc) {
        const Vec3 dq = wall_rot * (lc - cl);
        const double dist = dq.norm();
        if (dist >= r) return;
        nn = dq / dist, dep = r - dist;
        q = w.centre + wall_rot * cl;
      } else {
        // inside the solid: out through the nearest face
        int axis = 2, side = 1;
        double best = hi.z() - lc.z();
        for (int k = 0; k < 3; ++k) {
          if (hi[k] - lc[k] < best) best = hi[k] - lc[k], axis = k, side = 1;
          if (lc[k] - lo[k] < best) best = lc[k] - lo[k], axis = k, side = -1;
        }
        nn = side * wall_rot.col(axis);
        dep = r + best;
        q = c - best * nn;
      }
    } else {
      const double hc = n.dot(c - w.centre);
      if (hc >= r) return;
      dep = r - hc;
      q = c - hc * n;
    }
    add_deepest(cand, nc, {q, nn, nn, dep, 0, 1, feature});
    contact_depth = std::max(contact_depth, dep);
  };

  if (shape_kind[b] == ShapeKind::sphere) {
    sphere_wall(x[b], radius[b], 0);
  } else if (shape_kind[b] == ShapeKind::clump) {
    for (std::uint32_t k = 0; k < member_count[b]; ++k) {
      const auto& m = members[shape_index[b] + k];
      sphere_wall(x[b] + rot[b] * (m.centre * scale[b]), m.radius * scale[b], k);
    }
  } else if (rect && !over_face) {
    // A polyhedron against the box: the body-body path.
    ConvexShape& box = ts.wall_box;
    for (std::size_t i = 0; i < box.vertices.size(); ++i) box.vertices[i] = box.vertices[i].cwiseSign().cwiseProduct(half);
    for (std::size_t f = 0; f < 6; ++f) box.face_planes[f].offset = half[static_cast<int>(f / 2)];
    box.bounding_radius = half.norm();
    const ConvexShape& shp = body_shape(b);
    const Pose pose{rot[b], x[b]};
    // A held manifold (persistent_manifold.hpp), in the wall's own frame: the
    // box's face and its real edges are fixed there (the window's cut faces,
    // which move with the body, are out of its reach). Held only while the
    // clip's four points are all its points (no separate energy points).
    const Pose wall_pose{wall_rot, w.centre};
    const double hold = hold_state ? settings.manifold.hold_fraction : 0;  // of the depth at the query
    const bool held = law.law == ContactLaw::manifold && hold > 0 &&
                      take_held(s, *hold_state, hold_state->reference_on_a ? &shp : nullptr, wall_pose, pose, 1,
                                scale[b], radius[b], cand, nc, contact_depth);
    if (held) sharing = Sharing::shared;
    const ConvexContact cc = held ? ConvexContact{} : collide(box, box_pose, shp, pose, s.cache, ts.contact, settings.narrowphase);
    if (!held) {
      s.queried = true, s.from_cache = cc.from_cache;
      if (hold_state) hold_state->clear();
    }
    const bool overlapping = cc.status == ContactStatus::penetrating || cc.status == ContactStatus::failed;
    if (!held && overlapping && cc.distance < 0) {
      contact_depth = -cc.distance;
      if (law.law == ContactLaw::volume) {
        const double area_ref = max_face_area[shape_index[b]] * scale[b] * scale[b];
        const VolumeLaw vl = pair_volume_law(law, lp.kn, area_ref, contact_radius_of(b),
                                             std::numeric_limits<double>::infinity(), radius[b]);
        const VolumeContact vc = volume_contact(box, box_pose, shp, pose, vl, ts.contact);
        if (vc.active && vc.area > 0) {
          const double k = flat_stiffness(vl, vc, contact_depth);
          lp.c = 2 * zeta * std::sqrt(k / inv_mass[b]);
          volume_ks = k / law.material.kn_ks;
          cand[nc++] = {vc.point, vc.normal, vc.normal, contact_depth, vc.force.norm(), 1.0, kSingleFeature};
          volume_energy = vc.energy;
          s.couple = vc.couple;
        }
      } else if (law.law == ContactLaw::point) {
        cand[nc++] = {0.5 * (cc.point_a + cc.point_b), cc.normal, cc.normal, contact_depth, 0, 1, kSingleFeature};
      } else {
        const ContactManifold man = contact_manifold(box, box_pose, shp, pose, cc, s.cache, ts.contact, settings.manifold);
        sharing = Sharing::shared;
        take_manifold(man, cc, contact_depth, cand, nc, &ts, &all, &na);
        if (hold > 0 && nc > 0 && !all && man.kept == man.count && cand[0].feature != kSingleFeature)
          hold_manifold(man, box, box_pose, shp, pose, wall_pose, 1, scale[b], hold * contact_depth, *hold_state);
      }
    }
  } else if (law.law == ContactLaw::volume) {
    const Plane plane{n, n.dot(w.centre)};  // the half-space n . x <= n . c
    const ConvexShape& shp = body_shape(b);
    const Pose pose{rot[b], x[b]};
    const std::uint32_t lo = lowest_vertex(shp);
    const double dep = plane.offset - n.dot(pose.to_world(shp.vertices[lo]));
    if (dep > 0) {
      const double area_ref = max_face_area[shape_index[b]] * scale[b] * scale[b];
      const VolumeLaw vl = pair_volume_law(law, lp.kn, area_ref, contact_radius_of(b),
                                           std::numeric_limits<double>::infinity(), radius[b]);
      const VolumeContact vc = volume_wall_contact(shp, pose, plane, vl, ts.contact);
      if (vc.active && vc.area > 0) {
        contact_depth = dep;
        const double k = flat_stiffness(vl, vc, dep);
        lp.c = 2 * zeta * std::sqrt(k / inv_mass[b]);
        volume_ks = k / law.material.kn_ks;
        cand[nc++] = {vc.point, n, n, dep, vc.force.norm(), 1.0, kSingleFeature};
        volume_energy = vc.energy;
        s.couple = -vc.couple;  // the body is A of volume_wall_contact
      }
    }
  } else {
    const Plane plane{n, n.dot(w.centre)};  // the half-space n . x <= n . c
    const ConvexShape& shp = body_shape(b);
    const Pose pose{rot[b], x[b]};
    const std::uint32_t lo = lowest_vertex(shp);
    const double dlo = plane.offset - n.dot(pose.to_world(shp.vertices[lo]));
    if (dlo > 0) {
      contact_depth = dlo;
      const WallContact wc = wall_vertex_contact(shp, pose, plane, lo);
      if (law.law == ContactLaw::point) {
        // The deepest vertex: the gradient of the contact's depth. Where
        // several vertices tie for it to rounding (a face level with the
        // wall), their centre: a subgradient, the same for every order of
        // the vertices.
        const int nv = std::min(wc.vertex_count, WallContact::kMaxVertices);
        const double tie = dlo - 1e-12 * radius[b];
        Vec3 c = Vec3::Zero();
        int ties = 0;
        for (int i = 0; i < nv; ++i)
          if (wc.depths[i] >= tie) c += pose.to_world(shp.vertices[wc.vertices[i]]), ++ties;
        const Vec3 at = ties > 1 ? Vec3(c / ties) : pose.to_world(shp.vertices[lo]);
        cand[nc++] = {at, n, n, dlo, 0, 1, kSingleFeature};
      } else {
        const int nv = std::min(wc.vertex_count, WallContact::kMaxVertices);
        Vec3 pos[WallContact::kMaxVertices];
        double dep[WallContact::kMaxVertices];
        for (int i = 0; i < nv; ++i) pos[i] = pose.to_world(shp.vertices[wc.vertices[i]]), dep[i] = wc.depths[i];
        int sel[4];
        const int k = reduce_to_four(pos, dep, nv, n, sel);
        sharing = Sharing::shared;
        for (int i = 0; i < k; ++i) cand[nc++] = {pos[sel[i]], n, n, dep[sel[i]], 0, 1, wc.vertices[sel[i]]};
        if (nv > k) {
          std::vector<Candidate>& pts = ts.law_points;
          pts.clear();
          for (int i = 0; i < nv; ++i) pts.push_back({pos[i], n, n, dep[i], 0, 1, wc.vertices[i]});
          all = pts.data(), na = nv;
        }
      }
    }
  }
  finish();
}

}  // namespace polydem
