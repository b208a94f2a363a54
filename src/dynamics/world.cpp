// World: construction, bodies, accessors, results.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "polydem/contact/volume_law.hpp"
#include "polydem/geometry/exact_polyhedron.hpp"
#include "world_impl.hpp"

namespace polydem {
namespace {

void check_body(const World::Impl& w, std::uint32_t b, const char* what) {
  if (b >= w.x.size()) {
    std::ostringstream os;
    os << "World::" << what << ": body " << b << " out of range (" << w.x.size() << " bodies)";
    throw std::out_of_range(os.str());
  }
}

void check_settings(const WorldSettings& s) {
  auto bad = [](const std::string& key, double v, const char* expected) {
    std::ostringstream os;
    os << "World settings: " << key << " = " << v << ": expected " << expected;
    throw std::invalid_argument(os.str());
  };
  const auto& l = s.laws;
  if (!(l.material.kn > 0)) bad("kn", l.material.kn, "> 0");
  if (!(l.material.kn_ks > 0)) bad("kn_ks", l.material.kn_ks, "> 0");
  if (!(l.material.friction >= 0)) bad("friction", l.material.friction, ">= 0");
  if (!(l.restitution > 0 && l.restitution <= 1)) bad("restitution", l.restitution, "in (0, 1]");
  if (!(l.local_damping >= 0 && l.local_damping < 1)) bad("local_damping", l.local_damping, "in [0, 1)");
  if (!(l.rolling_friction >= 0)) bad("rolling_friction", l.rolling_friction, ">= 0");
  if (!(l.volume_exponent >= 1) || !std::isfinite(l.volume_exponent)) bad("volume_exponent", l.volume_exponent, ">= 1");
  if (!(l.volume_reference_area >= 0) || !std::isfinite(l.volume_reference_area))
    bad("volume_reference_area", l.volume_reference_area, ">= 0 (0: automatic)");
  if (!(l.volume_reference_depth >= 0) || !std::isfinite(l.volume_reference_depth))
    bad("volume_reference_depth", l.volume_reference_depth, ">= 0 (0: automatic)");
  if (!(s.dt >= 0) || !std::isfinite(s.dt)) bad("dt", s.dt, ">= 0 (0: automatic)");
  if (!(s.safety > 0 && s.safety <= 1)) bad("safety", s.safety, "in (0, 1]");
  if (!(s.limits.max_dt_fraction > 0)) bad("limits.max_dt_fraction", s.limits.max_dt_fraction, "> 0 (infinity: no check)");
  if (!(s.skin >= 0)) bad("skin", s.skin, ">= 0 (0: automatic)");
  if (s.threads < 1) bad("threads", s.threads, ">= 1");
  if (!s.gravity.allFinite()) bad("gravity", s.gravity.norm(), "finite");
}

}  // namespace

World::World(WorldSettings settings) : impl_(std::make_unique<Impl>()) {
  check_settings(settings);
  impl_->settings = settings;
}
World::~World() = default;
World::World(const World& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
World& World::operator=(const World& o) {
  if (this != &o) impl_ = std::make_unique<Impl>(*o.impl_);
  return *this;
}
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

const WorldSettings& World::settings() const { return impl_->settings; }
void World::set_settings(const WorldSettings& s) {
  check_settings(s);
  const bool skin_changed = s.skin != impl_->settings.skin;
  impl_->settings = s;
  impl_->forces_valid = false;
  if (skin_changed) impl_->list_valid = false;
  impl_->update_contact_radii();
}

std::uint32_t World::add_shape(ConvexShape shape) {
  if (shape.vertices.empty()) throw std::invalid_argument("World::add_shape: shape has no vertices");
  if (shape.face_planes.empty() || shape.adjacency_offsets.size() != shape.vertices.size() + 1) shape.finalize();
  double amax = 0;
  for (std::size_t f = 0; f < shape.face_count(); ++f) {
    const auto fv = shape.face(f);
    Vec3 a2 = Vec3::Zero();
    for (std::size_t i = 0; i < fv.size(); ++i)
      a2 += shape.vertices[fv[i]].cross(shape.vertices[fv[(i + 1) % fv.size()]]);
    amax = std::max(amax, 0.5 * a2.norm());
  }
  impl_->max_face_area.push_back(amax);
  impl_->lever_arm2.push_back(shape_lever_arm2(shape));
  impl_->shapes.push_back(std::move(shape));
  impl_->update_contact_radii();
  return static_cast<std::uint32_t>(impl_->shapes.size() - 1);
}
// The volume law's contact radii are computed only while it is the law (128
// plane clips per shape).
void World::Impl::update_contact_radii() {
  if (settings.laws.law != ContactLaw::volume || settings.laws.volume_calibration != VolumeCalibration::sphere_pair)
    return;
  while (contact_radius.size() < shapes.size()) contact_radius.push_back(polydem::contact_radius(shapes[contact_radius.size()]));
}

const ConvexShape& World::shape(std::uint32_t id) const { return impl_->shapes.at(id); }

BodyMass World::polyhedron_mass(std::uint32_t id, double density) const {
  const MassProperties mp = mass_properties(impl_->shapes.at(id));
  const double scale = impl_->shapes[id].bounding_radius;
  const double tol = 1e-6;
  const double imax = mp.inertia.cwiseAbs().maxCoeff();
  if (mp.centroid.norm() > tol * scale || std::abs(mp.inertia(0, 1)) > tol * imax ||
      std::abs(mp.inertia(0, 2)) > tol * imax || std::abs(mp.inertia(1, 2)) > tol * imax) {
    std::ostringstream os;
    os << "World::polyhedron_mass: shape " << id
       << " is not in its principal frame (centroid at the origin, diagonal inertia): centroid "
       << mp.centroid.transpose();
    throw std::invalid_argument(os.str());
  }
  return {density * mp.volume, density * mp.inertia.diagonal()};
}

BodyMass World::sphere_mass(double r, double density) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return {m, Vec3::Constant(0.4 * m * r * r)};
}

namespace {
std::uint32_t push_body(World::Impl& w, ShapeKind sk, std::uint32_t index, std::uint32_t count, double r0,
                        const BodyMass& m, const Vec3& x, const Quat4& q0, BodyKind kind) {
  if (!(m.mass > 0) || !(m.inertia.minCoeff() > 0) || !std::isfinite(m.mass) || !m.inertia.allFinite())
    throw std::invalid_argument("World: body mass and principal moments must be finite and > 0");
  if (!x.allFinite()) throw std::invalid_argument("World: body position must be finite");
  Quat4 q = q0;
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(n > 0) || !std::isfinite(n)) throw std::invalid_argument("World: orientation quaternion must be nonzero");
  for (double& c : q) c /= n;
  w.kind.push_back(kind);
  w.shape_kind.push_back(sk);
  w.shape_index.push_back(index);
  w.member_count.push_back(count);
  w.radius0.push_back(r0);
  w.scale.push_back(1.0);
  w.mass0.push_back(m.mass);
  w.inertia0.push_back(m.inertia);
  w.isotropic.push_back(m.inertia[0] == m.inertia[1] && m.inertia[1] == m.inertia[2]);
  w.x.push_back(x);
  w.v.push_back(Vec3::Zero());
  w.q.push_back(q);
  w.p.push_back({0, 0, 0, 0});
  w.rot.push_back(rotation_matrix(q));
  w.omega.push_back(Vec3::Zero());
  w.force.push_back(Vec3::Zero());
  w.torque.push_back(Vec3::Zero());
  w.contact_force.push_back(Vec3::Zero());
  w.applied_force.push_back(Vec3::Zero());
  w.applied_torque.push_back(Vec3::Zero());
  w.radius.push_back(r0);
  w.inv_mass.push_back(1.0 / m.mass);
  w.inertia.push_back(m.inertia);
  w.scaled_shapes.emplace_back();
  w.scaled_shapes.back().vertices.clear();
  w.driven_force_prev.push_back(Vec3::Zero());
  w.driven_disp.push_back(Vec3::Zero());
  w.list_valid = false;
  w.forces_valid = false;
  return static_cast<std::uint32_t>(w.x.size() - 1);
}
}  // namespace

std::uint32_t World::add_polyhedron(std::uint32_t shape, const BodyMass& m, const Vec3& x, const Quat4& q,
                                    BodyKind kind) {
  if (shape >= impl_->shapes.size()) throw std::out_of_range("World::add_polyhedron: unknown shape id");
  return push_body(*impl_, ShapeKind::polyhedron, shape, 0, impl_->shapes[shape].bounding_radius, m, x, q, kind);
}

std::uint32_t World::add_sphere(double r, const BodyMass& m, const Vec3& x, BodyKind kind) {
  if (!(r > 0) || !std::isfinite(r)) throw std::invalid_argument("World::add_sphere: radius must be > 0");
  return push_body(*impl_, ShapeKind::sphere, 0, 0, r, m, x, {1, 0, 0, 0}, kind);
}

std::uint32_t World::add_clump(std::span<const ClumpMember> mem, const BodyMass& m, const Vec3& x, const Quat4& q,
                               BodyKind kind) {
  if (mem.empty()) throw std::invalid_argument("World::add_clump: no members");
  double r0 = 0;
  for (const auto& c : mem) {
    if (!(c.radius > 0) || !c.centre.allFinite()) throw std::invalid_argument("World::add_clump: bad member");
    r0 = std::max(r0, c.centre.norm() + c.radius);
  }
  const auto first = static_cast<std::uint32_t>(impl_->members.size());
  impl_->members.insert(impl_->members.end(), mem.begin(), mem.end());
  return push_body(*impl_, ShapeKind::clump, first, static_cast<std::uint32_t>(mem.size()), r0, m, x, q, kind);
}

std::uint32_t World::add_wall(const Wall& wall) {
  if (!wall.centre.allFinite() || std::abs(wall.normal.norm() - 1) > 1e-9)
    throw std::invalid_argument("World::add_wall: centre must be finite and normal unit");
  if (!(wall.friction >= 0) || !(wall.kn >= 0)) throw std::invalid_argument("World::add_wall: friction, kn >= 0");
  impl_->walls.push_back(wall);
  impl_->wall_force_prev.push_back(Vec3::Zero());
  impl_->wall_disp.push_back(Vec3::Zero());
  impl_->list_valid = false;
  impl_->forces_valid = false;
  return static_cast<std::uint32_t>(impl_->walls.size() - 1);
}

std::size_t World::body_count() const { return impl_->x.size(); }
std::size_t World::wall_count() const { return impl_->walls.size(); }
ShapeKind World::shape_kind(std::uint32_t b) const { check_body(*impl_, b, "shape_kind"); return impl_->shape_kind[b]; }
BodyKind World::kind(std::uint32_t b) const { check_body(*impl_, b, "kind"); return impl_->kind[b]; }
std::uint32_t World::shape_of(std::uint32_t b) const { check_body(*impl_, b, "shape_of"); return impl_->shape_index[b]; }
double World::sphere_radius(std::uint32_t b) const { check_body(*impl_, b, "sphere_radius"); return impl_->radius[b]; }
std::span<const ClumpMember> World::clump_members(std::uint32_t b) const {
  check_body(*impl_, b, "clump_members");
  if (impl_->shape_kind[b] != ShapeKind::clump) return {};
  return {impl_->members.data() + impl_->shape_index[b], impl_->member_count[b]};
}
double World::bounding_radius(std::uint32_t b) const { check_body(*impl_, b, "bounding_radius"); return impl_->radius[b]; }
Vec3 World::position(std::uint32_t b) const { check_body(*impl_, b, "position"); return impl_->x[b]; }
Quat4 World::orientation(std::uint32_t b) const { check_body(*impl_, b, "orientation"); return impl_->q[b]; }
Pose World::pose(std::uint32_t b) const {
  check_body(*impl_, b, "pose");
  const auto& w = *impl_;
  // spheres do not keep their rotation matrix up to date (nothing reads it)
  return {w.shape_kind[b] == ShapeKind::sphere ? rotation_matrix(w.q[b]) : w.rot[b], w.x[b]};
}
Vec3 World::velocity(std::uint32_t b) const { check_body(*impl_, b, "velocity"); return impl_->v[b]; }
Vec3 World::angular_velocity(std::uint32_t b) const { check_body(*impl_, b, "angular_velocity"); return impl_->omega[b]; }
Vec3 World::angular_momentum(std::uint32_t b) const {
  check_body(*impl_, b, "angular_momentum");
  const auto& w = *impl_;
  if (w.isotropic[b]) return {w.p[b][1], w.p[b][2], w.p[b][3]};
  return w.rot[b] * body_angular_momentum(w.q[b], w.p[b]);
}
double World::mass(std::uint32_t b) const { check_body(*impl_, b, "mass"); return 1.0 / impl_->inv_mass[b]; }
Vec3 World::inertia(std::uint32_t b) const { check_body(*impl_, b, "inertia"); return impl_->inertia[b]; }
Vec3 World::force(std::uint32_t b) const { check_body(*impl_, b, "force"); return impl_->force[b]; }
Vec3 World::torque(std::uint32_t b) const { check_body(*impl_, b, "torque"); return impl_->torque[b]; }

void World::set_kind(std::uint32_t b, BodyKind k) {
  check_body(*impl_, b, "set_kind");
  impl_->kind[b] = k;
  if (k == BodyKind::fixed) set_velocity(b, Vec3::Zero()), set_angular_velocity(b, Vec3::Zero());
  impl_->forces_valid = false;
}
void World::set_position(std::uint32_t b, const Vec3& x) {
  check_body(*impl_, b, "set_position");
  impl_->x[b] = x;
  impl_->forces_valid = false;
}
void World::set_orientation(std::uint32_t b, const Quat4& q0) {
  check_body(*impl_, b, "set_orientation");
  auto& w = *impl_;
  const Vec3 l = angular_momentum(b);
  Quat4 q = q0;
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(n > 0)) throw std::invalid_argument("World::set_orientation: zero quaternion");
  for (double& c : q) c /= n;
  w.q[b] = q;
  w.rot[b] = rotation_matrix(q);
  if (!w.isotropic[b]) w.p[b] = conjugate_momentum(q, w.rot[b].transpose() * l);
  w.forces_valid = false;
}
void World::set_velocity(std::uint32_t b, const Vec3& v) { check_body(*impl_, b, "set_velocity"); impl_->v[b] = v; }
void World::set_angular_velocity(std::uint32_t b, const Vec3& om) {
  check_body(*impl_, b, "set_angular_velocity");
  auto& w = *impl_;
  w.omega[b] = om;
  const Vec3 lb = w.inertia[b].cwiseProduct(w.rot[b].transpose() * om);
  if (w.isotropic[b]) {
    const Vec3 l = w.rot[b] * lb;
    w.p[b] = {0, l[0], l[1], l[2]};
  } else {
    w.p[b] = conjugate_momentum(w.q[b], lb);
  }
}
void World::set_applied_load(std::uint32_t b, const Vec3& f, const Vec3& t) {
  check_body(*impl_, b, "set_applied_load");
  impl_->applied_force[b] = f;
  impl_->applied_torque[b] = t;
}
void World::set_scale(std::uint32_t b, double s) {
  check_body(*impl_, b, "set_scale");
  if (!(s > 0) || !std::isfinite(s)) throw std::invalid_argument("World::set_scale: scale must be > 0");
  auto& w = *impl_;
  if (w.scale[b] == s) return;
  const Vec3 om = w.omega[b];
  w.scale[b] = s;
  w.refresh_scaled(b);
  set_angular_velocity(b, om);  // keep omega; momentum follows the new inertia
  w.forces_valid = false;
}
double World::scale(std::uint32_t b) const { check_body(*impl_, b, "scale"); return impl_->scale[b]; }

void World::Impl::refresh_scaled(std::uint32_t b) {
  const double s = scale[b];
  radius[b] = radius0[b] * s;
  inv_mass[b] = 1.0 / (mass0[b] * s * s * s);
  inertia[b] = inertia0[b] * (s * s * s * s * s);
  if (shape_kind[b] == ShapeKind::polyhedron) {
    if (s == 1.0) {
      scaled_shapes[b] = ConvexShape{};
      scaled_shapes[b].vertices.clear();
    } else {
      ConvexShape c = shapes[shape_index[b]];
      for (auto& vtx : c.vertices) vtx *= s;
      for (auto& pl : c.face_planes) pl.offset *= s;
      c.bounding_radius *= s;
      scaled_shapes[b] = std::move(c);
    }
  }
}

Wall& World::wall(std::uint32_t i) { return impl_->walls.at(i); }
const Wall& World::wall(std::uint32_t i) const { return impl_->walls.at(i); }
void World::set_wall_velocity(std::uint32_t i, const Vec3& v) { impl_->walls.at(i).velocity = v; }

double World::time() const { return impl_->time; }
std::int64_t World::step_count() const { return impl_->steps; }
TimeStepEstimate World::estimate_time_step() const { return impl_->estimate(); }
TimeStepEstimate World::time_step() const {
  TimeStepEstimate e = impl_->estimate();
  e.used = impl_->dt();
  return e;
}

double World::Impl::dt() const {
  if (settings.dt > 0) return settings.dt;
  return estimate().used;
}

double shape_lever_arm2(const ConvexShape& shape) {
  // min over the faces at v of n_f . v; a face whose plane does not pass
  // the centroid on its inner side (n_f . v <= 0, not a shape of this pool)
  // counts as 0, which gives the conservative |v|^2
  std::vector<double> dmin(shape.vertex_count(), std::numeric_limits<double>::infinity());
  for (std::size_t f = 0; f < shape.face_count(); ++f) {
    const Vec3& n = shape.face_planes[f].normal;
    for (const std::uint32_t v : shape.face(f)) dmin[v] = std::min(dmin[v], std::max(0.0, n.dot(shape.vertices[v])));
  }
  double l2 = 0;
  for (std::size_t v = 0; v < shape.vertex_count(); ++v) {
    const double d = std::isfinite(dmin[v]) ? dmin[v] : 0.0;
    l2 = std::max(l2, shape.vertices[v].squaredNorm() - d * d);
  }
  return std::max(l2, 0.0);
}

double World::Impl::max_contact_stiffness() const {
  double kn = settings.laws.material.kn;
  for (const auto& wl : walls) kn = std::max(kn, wl.kn);
  // The volume law's largest stiffness: the largest face pressed flat (the
  // stiffness at fixed S, VolumeLaw::stiffness). A pair's flat contact has at
  // most the smaller of the two largest faces, and the sphere-pair calibration
  // softens as the contact radii and d_ref grow, so for bodies whose contact
  // radius grows with their size the bound is the largest over the bodies of
  // the body against a copy of itself and against a wall. p = 2: c A^2 at
  // every depth; p != 2: at the reference depth (for p < 2 the flat stiffness
  // grows without bound as the depth goes to 0).
  const auto& law = settings.laws;
  const auto& m = law.material;
  // largest_face: no flat contact of a pair is stiffer than kn (p = 2)
  if (law.law == ContactLaw::volume &&
      (law.volume_reference_area > 0 || law.volume_calibration == VolumeCalibration::sphere_pair)) {
    const double kn_wall = kn;  // the largest of kn and the walls' kn
    double kvol = 0;
    for (std::uint32_t b = 0; b < x.size(); ++b) {
      if (shape_kind[b] != ShapeKind::polyhedron) continue;
      const double r = radius[b], amax = max_face_area[shape_index[b]] * scale[b] * scale[b];
      const double d = law.volume_reference_depth > 0 ? law.volume_reference_depth : 0.01 * r;
      auto flat = [&](const VolumeLaw& vl) { return vl.stiffness(amax * d, amax); };
      if (law.volume_reference_area > 0) {
        kvol = std::max(kvol, flat(VolumeLaw::matching(kn_wall, law.volume_reference_area, law.volume_exponent, d)));
      } else {
        const double rc = contact_radius[shape_index[b]] * scale[b];
        kvol = std::max({kvol, flat(VolumeLaw::matching_spheres(m.kn, rc, rc, d, law.volume_exponent)),
                         flat(VolumeLaw::matching_spheres(kn_wall, rc, std::numeric_limits<double>::infinity(), d,
                                                          law.volume_exponent))});
      }
    }
    kn = std::max(kn, kvol);
  }
  // manifold law: the points of a polyhedron contact share
  // E = 1/2 kn (sum d_i^q)^(2/q), whose Hessian in the depths reaches
  // 2^(2/q - 1) (q - 1) kn (two points of equal depth rocking against each
  // other: 4.16 kn for q = 8); each point's tangential spring stays <= ks
  if (law.law == ContactLaw::manifold) {
    bool polyhedra = false;
    for (std::uint32_t b = 0; b < x.size() && !polyhedra; ++b) polyhedra = shape_kind[b] == ShapeKind::polyhedron;
    if (polyhedra) kn *= manifold_stiffness_factor();
  }
  return kn;
}

TimeStepEstimate World::Impl::estimate() const {
  // The bound of time_step.hpp: per free body g_b (largest eigenvalue of the
  // 2 x 2 form of its normal and tangential compliance), paired with the
  // largest g of the other free bodies.
  TimeStepEstimate e;
  e.safety = settings.safety;
  const auto& m = settings.laws.material;
  const double kn = max_contact_stiffness();
  bool friction = m.friction > 0;
  double kn_points = m.kn;  // the linear springs' stiffness, which sets every point's ks
  for (const auto& wl : walls) friction = friction || wl.friction > 0, kn_points = std::max(kn_points, wl.kn);
  const double ks = friction ? std::min(kn, kn_points) / m.kn_ks : 0.0;
  const double inf = std::numeric_limits<double>::infinity();
  struct Term {
    double g = 0, mass = 0, normal_t = 0, normal_r = 0, tangential = 0;
  };
  std::vector<Term> terms(x.size());
  // the two largest g and the two smallest masses over free bodies
  double g1 = 0, g2 = 0, m1 = inf, m2 = inf, rho = 0;
  std::uint32_t b_g1 = 0, b_m1 = 0, n_free = 0;
  auto is_free = [&](std::uint32_t b) { return kind[b] == BodyKind::free || kind[b] == BodyKind::force_driven; };
  for (std::uint32_t b = 0; b < x.size(); ++b) {
    if (!is_free(b)) continue;
    ++n_free;
    const double mass = 1.0 / inv_mass[b];
    const double imin = inertia[b].minCoeff();
    double l2 = 0, r = radius[b];
    if (shape_kind[b] == ShapeKind::polyhedron) {
      l2 = lever_arm2[shape_index[b]] * scale[b] * scale[b];
    } else if (shape_kind[b] == ShapeKind::clump) {
      double lc = 0;
      for (std::uint32_t k = 0; k < member_count[b]; ++k) lc = std::max(lc, members[shape_index[b] + k].centre.norm());
      l2 = lc * lc * scale[b] * scale[b];
    }
    Term t;
    t.mass = mass;
    t.normal_t = kn / mass;
    t.normal_r = kn * l2 / imin;
    t.tangential = ks * (1 / mass + r * r / imin);
    const double a = t.normal_t + t.normal_r, d = t.tangential, off = std::sqrt(kn * ks * l2) * r / imin;
    t.g = 0.5 * (a + d) + std::sqrt(0.25 * (a - d) * (a - d) + off * off);
    terms[b] = t;
    if (t.g > g1) g2 = g1, g1 = t.g, b_g1 = b;
    else if (t.g > g2) g2 = t.g;
    if (mass < m1) m2 = m1, m1 = mass, b_m1 = b;
    else if (mass < m2) m2 = mass;
    rho = std::max(rho, t.g * mass / kn);
  }
  // the modes' damping ratio: zeta sqrt(m_t omega^2 / kn) <= zeta sqrt(max rho)
  // (time_step.hpp), the same for every pair
  const double zeta = damping_ratio_from_restitution(settings.laws.restitution);
  const double ze = zeta * std::sqrt(rho);
  const double factor = std::sqrt(1 + ze * ze) - ze;
  e.translation = e.contact = e.critical = inf;
  std::uint32_t best = 0, partner = 0;
  bool partner_free = false;
  double best_factor = 1;
  for (std::uint32_t b = 0; b < x.size(); ++b) {
    if (!is_free(b)) continue;
    const Term& t = terms[b];
    const bool top = b == b_g1;
    const double go = n_free > 1 ? (top ? g2 : g1) : 0.0;
    const double mo = n_free > 1 ? (b == b_m1 ? m2 : m1) : inf;
    e.translation = std::min(e.translation, 2 / std::sqrt(kn * (1 / t.mass + 1 / mo)));
    const double w2 = t.g + go;
    const double undamped = 2 / std::sqrt(w2);
    e.contact = std::min(e.contact, undamped);
    if (undamped * factor < e.critical) {
      e.critical = undamped * factor, best = b, best_factor = factor;
      partner_free = n_free > 1;
      if (partner_free) {
        partner = b_g1;
        if (top) {  // the second largest g: find its body (ties: the first)
          for (std::uint32_t c = 0; c < x.size(); ++c)
            if (c != b && is_free(c) && terms[c].g == g2) { partner = c; break; }
        }
      }
    }
  }
  std::ostringstream os;
  os.precision(4);
  if (n_free == 0) {
    e.critical = inf;
    e.used = settings.dt > 0 ? settings.dt : 0;
    os << "no free bodies";
  } else {
    const Term& t = terms[best];
    e.damping_factor = best_factor;
    e.limiting_body = best;
    const char* mode = t.normal_t >= t.normal_r && t.normal_t >= t.tangential ? "translation (kn / m)"
                       : t.normal_r >= t.tangential ? "rotation through the normal spring (kn L^2 / I_min)"
                                                    : "the tangential spring (ks (1/m + R^2 / I_min))";
    os << "contact of body " << best;
    if (partner_free) os << " with body " << partner << " (the free body of largest compliance)";
    else os << " with a fixed body or wall";
    os << ", dominated by " << mode << ": 2 / sqrt(g_b + g_o) = " << e.contact << " s, kn = " << kn << " N/m";
    if (ks > 0) os << ", ks = " << ks << " N/m";
    if (zeta > 0)
      os << ", viscous damping ratio " << zeta << ", " << ze << " in the mode (factor " << best_factor << ")";
    e.used = e.critical * settings.safety;
  }
  e.overridden = settings.dt > 0;
  if (e.overridden) {
    e.used = settings.dt;
    os << "; dt fixed by the user";
  }
  e.limiting = os.str();
  return e;
}

EnergyTerms World::energy() const {
  const auto& w = *impl_;
  EnergyTerms e = w.energy;
  e.kinetic_translation = e.kinetic_rotation = e.gravity_potential = 0;
  e.elastic_normal = e.elastic_tangential = 0;
  for (std::size_t b = 0; b < w.x.size(); ++b) {
    if (w.kind[b] == BodyKind::fixed) continue;
    const double m = 1.0 / w.inv_mass[b];
    e.kinetic_translation += 0.5 * m * w.v[b].squaredNorm();
    const Vec3 ob = w.rot[b].transpose() * w.omega[b];
    e.kinetic_rotation += 0.5 * ob.dot(w.inertia[b].cwiseProduct(ob));
    e.gravity_potential -= m * w.settings.gravity.dot(w.x[b]);
  }
  for (const auto* list : {&w.slots, &w.wall_slots})
    for (const auto& s : *list) e.elastic_normal += s.elastic_n, e.elastic_tangential += s.elastic_t;
  e.balance = e.mechanical() - e.reference - e.work_walls - e.work_driven + e.dissipated();
  return e;
}

void World::reset_energy() {
  auto& w = *impl_;
  w.energy = EnergyTerms{};
  w.energy.reference = energy().mechanical();
}

double World::unbalanced_force_ratio() const {
  const auto& w = *impl_;
  double fsum = 0, csum = 0;
  std::size_t nf = 0, nc = 0;
  for (std::size_t b = 0; b < w.x.size(); ++b)
    if (w.kind[b] == BodyKind::free || w.kind[b] == BodyKind::force_driven) fsum += w.force[b].norm(), ++nf;
  for (const auto* list : {&w.slots, &w.wall_slots})
    for (const auto& s : *list)
      if (s.count > 0) csum += s.force_b.norm(), ++nc;
  if (nc == 0 || nf == 0 || csum == 0) return 0;
  return (fsum / nf) / (csum / nc);
}

std::size_t World::contact_count() const {
  std::size_t n = 0;
  for (const auto& s : impl_->slots) n += s.count > 0;
  return n;
}

double World::coordination_number() const {
  std::size_t nf = 0;
  for (auto k : impl_->kind) nf += k == BodyKind::free || k == BodyKind::force_driven;
  return nf ? 2.0 * contact_count() / nf : 0;
}

void World::contacts(std::vector<ContactRecord>& out) const {
  out.clear();
  const auto& w = *impl_;
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& s : pass ? w.wall_slots : w.slots)
      for (int i = 0; i < s.count; ++i) {
        ContactRecord r;
        const double sign = pass ? -1.0 : 1.0;  // wall slots store the force on the body
        r.wall = pass == 1;
        r.body_a = pass ? s.b : s.a;
        r.body_b = pass ? s.a : s.b;
        r.point = s.result[i].position;
        r.normal = sign * s.result[i].normal;
        r.depth = s.result[i].depth;
        r.normal_force = sign * s.result[i].fn;
        r.tangential_force = sign * s.result[i].ft;
        r.sliding = s.result[i].sliding;
        out.push_back(r);
      }
}

const StepProfile& World::profile() const { return impl_->profile; }
void World::reset_profile() { impl_->profile = StepProfile{}; }

}  // namespace polydem
