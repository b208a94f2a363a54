// Contact points per pair of shape kinds (contact_points.hpp): the table and
// its functions. The geometry comes from the narrowphase units (GJK/EPA and
// its certified cache, the manifold clip and its held form, the exact
// overlap, the closed forms of spheres); this unit only turns their results
// into the one record the laws read.
#include "polydem/contact/contact_points.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "polydem/contact/point_reduction.hpp"
#include "polydem/contact/sphere_contacts.hpp"
#include "polydem/contact/wall_contact.hpp"

namespace polydem {

ConvexShape wall_box_shape() {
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

void ContactPoints::add_deepest(const ContactPoint& c) {
  if (count < kMaxPoints) {
    point[count++] = c;
    return;
  }
  int shallow = 0;
  for (int i = 1; i < count; ++i)
    if (point[i].depth < point[shallow].depth) shallow = i;
  if (point[shallow].depth < c.depth) point[shallow] = c;
}

VolumeLaw pair_volume_law(const VolumeLawChoice& choice, double area_ref, double rc1, double rc2, double r_min) {
  const double d = choice.reference_depth > 0 ? choice.reference_depth : 0.01 * r_min;
  if (choice.reference_area > 0) return VolumeLaw::matching(choice.kn, choice.reference_area, choice.exponent, d);
  if (choice.sphere_pair) return VolumeLaw::matching_spheres(choice.kn, rc1, rc2, d, choice.exponent);
  return VolumeLaw::matching(choice.kn, area_ref, choice.exponent, d);
}

namespace {

static_assert(kManifoldEnergyExponent == 8, "take_manifold's smooth maximum takes three square roots");

/// The contact's normal stiffness at fixed S, (p - 1) c V^(p-2) |S|^2: a flat
/// contact's dF/dd (VolumeLaw::stiffness); the dashpot and the tangential
/// spring use it. p = 1 has none (a flat contact's force c A does not change
/// with depth): then the secant stiffness |F| / depth.
double flat_stiffness(const VolumeLaw& vl, const VolumeContact& vc, double depth) {
  const double k = vl.stiffness(vc.volume, vc.area);
  return k > 0 ? k : vc.force.norm() / depth;
}

/// The volume law's one point, its energy, stiffness and couple.
void take_volume(const VolumeContact& vc, const VolumeLaw& vl, const Vec3& normal, double depth, ContactPoints& out) {
  out.point[out.count++] = {vc.point, normal, normal, depth, vc.force.norm(), 1.0, kSingleFeature};
  out.volume_energy = vc.energy;
  out.volume_stiffness = flat_stiffness(vl, vc, depth);
}

/// A manifold's points for the law: the four kept ones with positive depth
/// (tangential history; no point below the reference face: the contact's
/// witness point). With `every`, a clipped manifold's every kept point with
/// positive depth too, in q.all_points (out.all: the normal law's points).
void take_manifold(const ContactManifold& man, const ConvexContact& cc, double depth, ContactQuery& q, bool every,
                   ContactPoints& out) {
  const ContactPoint single{0.5 * (cc.point_a + cc.point_b), cc.normal, cc.normal, depth, 0, 1, kSingleFeature};
  for (int i = 0; i < man.count; ++i) {
    const ManifoldPoint& mp = man.points[i];
    if (mp.depth > 0)
      out.point[out.count++] = {mp.position, man.reference_normal, mp.direction, mp.depth, 0, 1, mp.feature};
  }
  if (out.count == 0) {
    out.point[out.count++] = single;
    return;
  }
  if (every && man.clipped && man.kept > out.count) {
    std::vector<ContactPoint>& pts = *q.all_points;
    pts.clear();
    for (int i = 0; i < man.kept; ++i) {
      const ManifoldPoint& mp = q.workspace->manifold_points[static_cast<std::size_t>(i)];
      if (mp.depth > 0) pts.push_back({mp.position, man.reference_normal, mp.direction, mp.depth, 0, 1, mp.feature});
    }
    out.all = pts.data(), out.all_count = static_cast<int>(pts.size());
  }
  if (!man.clipped) return;
  // A clip whose energy depth, the smooth maximum (sum d_i^q)^(1/q) of its
  // points, is below the contact's depth has missed the deepest feature (the
  // normal lies in an edge's normal cone within the alignment of a face, and
  // the other body's deepest vertex is beyond that face's sides): the single
  // point takes over. Its energy 1/2 kn d^2 equals the clip's where the two
  // meet, so the switch is continuous in energy (1e-6: the clip and the
  // narrowphase agree on one vertex's depth only to their rounding).
  const ContactPoint* ep = out.all ? out.all : out.point;
  const int en = out.all ? out.all_count : out.count;
  double dm = 0, sum = 0;
  for (int i = 0; i < en; ++i) dm = std::max(dm, ep[i].depth);
  for (int i = 0; i < en; ++i) {
    const double r = ep[i].depth / dm, r2 = r * r, r4 = r2 * r2;
    sum += r4 * r4;  // r^q, q = 8
  }
  if (dm * std::sqrt(std::sqrt(std::sqrt(sum))) >= (1 - 1e-6) * depth) return;
  out.count = 0;
  out.point[out.count++] = single;
  out.all = nullptr, out.all_count = 0;
}

/// The held manifold at poses pa, pb (persistent_manifold.hpp) as the
/// contact's points, those with positive depth; false (nothing taken) when
/// no clip is held, the motion since it exceeds its tolerance, a vertex of
/// `incident` (the incident body's shape; null: not checked) is deeper than
/// the held points or no point is below the reference face: then the caller
/// queries and clips.
bool take_held(PersistentManifold& hold, const ConvexShape* incident, const Pose& pa, const Pose& pb, double scale_a,
               double scale_b, double reach_b, ContactPoints& out) {
  ContactManifold man;
  if (!update_held_manifold(hold, incident, pa, pb, scale_a, scale_b, reach_b, man)) return false;
  for (int i = 0; i < man.count; ++i) {
    const ManifoldPoint& mp = man.points[i];
    if (mp.depth > 0) {
      out.point[out.count++] = {mp.position, man.reference_normal, mp.direction, mp.depth, 0, 1, mp.feature};
      out.depth = std::max(out.depth, mp.depth);
    }
  }
  out.from_hold = out.count > 0;
  return out.from_hold;
}

void add_sphere_contact(const SphereContact& sc, std::uint64_t feature, ContactPoints& out) {
  ContactPoint p;
  if (!sphere_point(sc, feature, p)) return;
  out.add_deepest(p);
  out.depth = std::max(out.depth, p.depth);
}

/// A side's spheres: its members (clump) or itself.
std::uint32_t sphere_count(const ContactSide& s) { return s.kind == ShapeKind::clump ? s.member_count : 1; }
void sphere_at(const ContactSide& s, std::uint32_t k, Vec3& c, double& r) {
  if (s.kind == ShapeKind::clump) {
    c = *s.centre + *s.rotation * (s.members[k].centre * s.scale);
    r = s.members[k].radius * s.scale;
  } else {
    c = *s.centre, r = s.radius;
  }
}

/// Two convex solids, A at pa and B at pb, as the fresh (not held) contact
/// path sees them. A is a body (frame_a = pa) or a wall's box solid (`wall`:
/// frame_a is the wall's own frame, every point the clip kept feeds the normal
/// law, and a clip is held only while its four points are all of them; no
/// single point is held). The volume law's calibration inputs: the reference
/// face area, the two contact radii (rc_b infinite for a wall) and the
/// smaller bounding radius.
struct ConvexPair {
  const ConvexShape& a;
  Pose pa;
  const ConvexShape& b;
  Pose pb;
  Pose frame_a;
  double scale_a, scale_b;
  double area_ref, rc_a, rc_b, r_min;
  bool wall;
};

/// The narrowphase with the pair's cache, then the law's geometry: the
/// exact overlap (volume), the witness point (point) or the clip (manifold,
/// held for later steps when `hold` > 0).
void fresh_convex_points(const ConvexPair& p, ContactQuery& q, double hold, ContactPoints& out) {
  const ConvexContact cc = collide(p.a, p.pa, p.b, p.pb, *q.cache, *q.workspace, *q.narrowphase);
  out.queried = true, out.from_cache = cc.from_cache;
  if (q.hold) q.hold->clear();
  const bool overlapping = cc.status == ContactStatus::penetrating || cc.status == ContactStatus::failed;
  if (!overlapping || cc.distance >= 0) return;
  out.depth = -cc.distance;
  if (q.geometry == PointGeometry::overlap) {
    // GJK/EPA (warm) only decides whether the exact overlap is worth computing.
    const VolumeLaw vl = pair_volume_law(q.volume, p.area_ref, p.rc_a, p.rc_b, p.r_min);
    const VolumeContact vc = volume_contact(p.a, p.pa, p.b, p.pb, vl, *q.workspace);
    if (vc.active && vc.area > 0) {
      take_volume(vc, vl, vc.normal, out.depth, out);
      out.couple = vc.couple;
    }
  } else if (q.geometry == PointGeometry::witness) {
    out.point[out.count++] = {0.5 * (cc.point_a + cc.point_b), cc.normal, cc.normal, out.depth, 0, 1, kSingleFeature};
  } else {
    const ContactManifold man = contact_manifold(p.a, p.pa, p.b, p.pb, cc, *q.cache, *q.workspace, *q.manifold);
    out.shared = true;
    take_manifold(man, cc, out.depth, q, p.wall, out);
    const bool clip_held = out.count > 0 && out.point[0].feature != kSingleFeature &&
                           (!p.wall || (!out.all && man.kept == man.count));
    if (hold > 0 && clip_held)
      hold_manifold(man, p.a, p.pa, p.b, p.pb, p.frame_a, p.scale_a, p.scale_b, hold * out.depth, *q.hold);
    else if (hold > 0 && !p.wall && out.count == 1 && cc.from_cache)  // its feature certified this step
      hold_single(p.pa, p.pb, p.scale_a, p.scale_b, hold * out.depth, *q.hold);
  }
}

// --- body pairs ---------------------------------------------------------

/// Polyhedron against polyhedron: the law's geometry, with the pair's
/// certified cache and (manifold law) its held clip.
void polyhedron_polyhedron(const ContactSide& a, const ContactSide& b, ContactQuery& q, ContactPoints& out) {
  const ConvexShape& sa = *a.shape;
  const ConvexShape& sb = *b.shape;
  const Pose pa{*a.rotation, *a.centre}, pb{*b.rotation, *b.centre};
  ContactCache& cache = *q.cache;
  // A held manifold (persistent_manifold.hpp) while the bodies have barely
  // moved since its clip: no query, no clip.
  const double hold = q.hold ? q.manifold->hold_fraction : 0;  // of the depth at the query
  const bool manifold = q.geometry == PointGeometry::manifold;
  bool held = manifold && hold > 0 &&
              take_held(*q.hold, q.hold->reference_on_a ? &sb : &sa, pa, pb, a.scale, b.scale, b.radius, out);
  // a held single point: the cached feature's depth, without the certificate
  ConvexContact fc;
  if (!held && manifold && hold > 0 && single_held_within(*q.hold, pa, pb, a.scale, b.scale, b.radius) &&
      feature_contact(sa, pa, sb, pb, cache, fc, *q.narrowphase) && fc.distance < 0) {
    out.depth = -fc.distance;
    out.point[out.count++] = {0.5 * (fc.point_a + fc.point_b), fc.normal, fc.normal, out.depth, 0, 1, kSingleFeature};
    held = out.from_hold = true;
  }
  if (held) {
    out.shared = true;
    return;
  }
  fresh_convex_points({sa, pa, sb, pb, pa, a.scale, b.scale, std::min(a.max_face_area, b.max_face_area),
                       a.contact_radius, b.contact_radius, std::min(a.radius, b.radius), false},
                      q, hold, out);
}

/// A polyhedron against the spheres of a sphere or clump: the exact closest
/// point per member; `flip`: the polyhedron is side b.
template <bool flip>
void polyhedron_spheres(const ContactSide& a, const ContactSide& b, ContactQuery&, ContactPoints& out) {
  const ContactSide& poly = flip ? b : a;
  const ContactSide& balls = flip ? a : b;
  const Pose pose{*poly.rotation, *poly.centre};
  for (std::uint32_t k = 0; k < sphere_count(balls); ++k) {
    Vec3 c;
    double r;
    sphere_at(balls, k, c, r);
    if ((c - *poly.centre).squaredNorm() > (r + poly.radius) * (r + poly.radius)) continue;
    SphereContact sc = polyhedron_sphere(*poly.shape, pose, c, r);
    if (flip) sc.normal = -sc.normal, std::swap(sc.point_a, sc.point_b);
    add_sphere_contact(sc, k, out);
  }
}

/// Spheres and clumps. Only a member that reaches the other body's bounding
/// sphere can touch one of its members: farther than r_i + R from the
/// other's centre means farther than r_i + r_j from every member j (the
/// margin covers the rounding of R). The members that remain keep their
/// order, so the contacts are those of the all-pairs loop.
void spheres_spheres(const ContactSide& a, const ContactSide& b, ContactQuery&, ContactPoints& out) {
  constexpr std::uint32_t kMaxMembers = 256;  // larger clumps take the all-pairs loop
  struct Near {
    std::array<Vec3, kMaxMembers> centre;
    std::array<double, kMaxMembers> radius;
    std::array<std::uint32_t, kMaxMembers> index;
    std::uint32_t count = 0;
  };
  const auto near = [](const ContactSide& body, const ContactSide& other, Near& n_out) {
    n_out.count = 0;
    const std::uint32_t n = sphere_count(body);
    const bool filter = n > 1;
    for (std::uint32_t k = 0; k < n; ++k) {
      Vec3 c;
      double r;
      sphere_at(body, k, c, r);
      const double reach = (r + other.radius) * (1 + 1e-9);
      if (filter && (c - *other.centre).squaredNorm() > reach * reach) continue;
      n_out.centre[n_out.count] = c, n_out.radius[n_out.count] = r, n_out.index[n_out.count] = k;
      ++n_out.count;
    }
  };
  if (sphere_count(a) <= kMaxMembers && sphere_count(b) <= kMaxMembers) {
    Near na, nb;  // on the stack: ~18 kB
    near(a, b, na);
    near(b, a, nb);
    for (std::uint32_t i = 0; i < na.count; ++i)
      for (std::uint32_t j = 0; j < nb.count; ++j)
        add_sphere_contact(sphere_sphere(na.centre[i], na.radius[i], nb.centre[j], nb.radius[j]),
                           na.index[i] * 65536u + nb.index[j], out);
    return;
  }
  const std::uint32_t na = sphere_count(a), nb = sphere_count(b);
  for (std::uint32_t i = 0; i < na; ++i) {
    Vec3 ca;
    double ra;
    sphere_at(a, i, ca, ra);
    for (std::uint32_t j = 0; j < nb; ++j) {
      Vec3 cb;
      double rb;
      sphere_at(b, j, cb, rb);
      add_sphere_contact(sphere_sphere(ca, ra, cb, rb), i * 65536u + j, out);
    }
  }
}

/// Two single spheres: one closed form, no member filter.
void sphere_sphere_points(const ContactSide& a, const ContactSide& b, ContactQuery&, ContactPoints& out) {
  add_sphere_contact(sphere_sphere(*a.centre, a.radius, *b.centre, b.radius), 0, out);
}

using PairFn = void (*)(const ContactSide&, const ContactSide&, ContactQuery&, ContactPoints&);
/// Indexed [kind of a][kind of b] (ShapeKind: polyhedron, sphere, clump).
constexpr PairFn kPairTable[kShapeKindCount][kShapeKindCount] = {
    {polyhedron_polyhedron, polyhedron_spheres<false>, polyhedron_spheres<false>},
    {polyhedron_spheres<true>, sphere_sphere_points, spheres_spheres},
    {polyhedron_spheres<true>, spheres_spheres, spheres_spheres},
};

// --- walls ----------------------------------------------------------------

/// A sphere (centre c, radius r) against the wall's solid: the closest
/// point of the box (or the plane), or out through the nearest face from
/// inside.
bool sphere_wall_contact(const WallSolid& w, const Mat3& wall_rot, double thick, const Vec3& c, double r,
                         std::uint64_t feature, ContactPoint& p) {
  const Vec3& n = w.n;
  Vec3 nn = n;
  double dep;
  Vec3 q;  // the solid's point nearest c (its surface point where c is inside)
  if (w.rectangle) {
    // closest point of the whole box [-hu, hu] x [-hv, hv] x [-t, 0]
    const Vec3 rr = c - w.centre;
    const Vec3 lc(rr.dot(w.u), rr.dot(w.v), rr.dot(n));
    const Vec3 lo(-w.half_u, -w.half_v, -thick), hi(w.half_u, w.half_v, 0);
    const Vec3 cl = lc.cwiseMax(lo).cwiseMin(hi);
    if (cl != lc) {
      const Vec3 dq = wall_rot * (lc - cl);
      const double dist = dq.norm();
      if (dist >= r) return false;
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
    if (hc >= r) return false;
    dep = r - hc;
    q = c - hc * n;
  }
  p = {q, nn, nn, dep, 0, 1, feature};
  return true;
}

void sphere_wall(const WallSolid& w, const Mat3& wall_rot, double thick, const Vec3& c, double r,
                 std::uint64_t feature, ContactPoints& out) {
  ContactPoint p;
  if (!sphere_wall_contact(w, wall_rot, thick, c, r, feature, p)) return;
  out.add_deepest(p);
  out.depth = std::max(out.depth, p.depth);
}

Mat3 wall_rotation(const WallSolid& w) {
  Mat3 m;
  m.col(0) = w.u, m.col(1) = w.v, m.col(2) = w.n;
  return m;
}

/// A sphere or clump against a wall solid: one point per touching member.
void spheres_wall(const WallSolid& w, const ContactSide& b, ContactQuery&, ContactPoints& out) {
  if (w.n.dot(*b.centre - w.centre) > b.radius) return;  // beyond the wall's face plane
  const double thick = w.thickness > 0 ? w.thickness : 4 * b.radius;
  const Mat3 wall_rot = wall_rotation(w);
  for (std::uint32_t k = 0; k < sphere_count(b); ++k) {
    Vec3 c;
    double r;
    sphere_at(b, k, c, r);
    sphere_wall(w, wall_rot, thick, c, r, b.kind == ShapeKind::clump ? k : 0, out);
  }
}

/// A polyhedron against a wall solid. Over a rectangle's face, or against a
/// plane, the half-space of the face is the solid exactly and the vertices
/// below it are the contact (no clip whose faces change). Near a rectangle's
/// edges, the box solid cut to a window around the body meets it through the
/// body-body path (GJK/EPA, the clip, the exact overlap).
void polyhedron_wall(const WallSolid& w, const ContactSide& b, ContactQuery& q, ContactPoints& out) {
  const Vec3& n = w.n;  // from the wall (a) into the free space, towards the body (b)
  const Vec3& xb = *b.centre;
  const double h = n.dot(xb - w.centre);
  const bool rect = w.rectangle;
  if (h > b.radius) return;  // beyond the wall's face plane
  // The rectangle's box solid in wall coordinates (u, v, n; origin at the
  // rectangle's centre): [-hu, hu] x [-hv, hv] x [-t, 0]. For a body of
  // bounding radius R at (cu, cv, h), only the part within R of its centre
  // matters: the box is cut to the window [c - R - margin, c + R + margin] in
  // u and v, whose cut faces the body cannot reach, and whose real edges are
  // the rectangle's.
  const double rb_ = b.radius;
  const double thick = w.thickness > 0 ? w.thickness : 4 * rb_;
  const Vec3 rel = xb - w.centre;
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
  ContactCache& cache = *q.cache;
  // A polyhedron against the face's plane (a plane wall, or a rectangle over
  // its face): nothing is held, and its lowest vertex, by hill climbing from
  // last step's (kept in hint_b over a rectangle, where the box query keeps the
  // body's), decides whether it reaches the plane before anything else is
  // computed.
  auto lowest_vertex = [&](const ConvexShape& shp) {
    if (q.hold) q.hold->clear();
    std::uint32_t& hint = rect ? cache.hint_b : cache.hint_a;
    hint = shp.support(-(b.rotation->transpose() * n), hint < shp.vertex_count() ? hint : 0);
    return hint;
  };
  const double u0 = std::max(-w.half_u, cu - rb_ - margin), u1 = std::min(w.half_u, cu + rb_ + margin);
  const double v0 = std::max(-w.half_v, cv - rb_ - margin), v1 = std::min(w.half_v, cv + rb_ + margin);
  if (rect && (u0 >= u1 || v0 >= v1 || h < -thick - rb_)) return;
  const Mat3 wall_rot = wall_rotation(w);
  const ConvexShape& shp = *b.shape;
  const Pose pose{*b.rotation, xb};
  if (rect && !over_face) {
    // A polyhedron against the box: the body-body path.
    const Vec3 half(0.5 * (u1 - u0), 0.5 * (v1 - v0), 0.5 * thick);
    const Pose box_pose{wall_rot, w.centre + 0.5 * (u0 + u1) * w.u + 0.5 * (v0 + v1) * w.v - half.z() * n};
    ConvexShape& box = *q.wall_box;
    for (std::size_t i = 0; i < box.vertices.size(); ++i) box.vertices[i] = box.vertices[i].cwiseSign().cwiseProduct(half);
    for (std::size_t f = 0; f < 6; ++f) box.face_planes[f].offset = half[static_cast<int>(f / 2)];
    box.bounding_radius = half.norm();
    // A held manifold (persistent_manifold.hpp), in the wall's own frame: the
    // box's face and its real edges are fixed there (the window's cut faces,
    // which move with the body, are out of its reach). Held only while the
    // clip's four points are all its points (no separate energy points).
    const Pose wall_pose{wall_rot, w.centre};
    const double hold = q.hold ? q.manifold->hold_fraction : 0;  // of the depth at the query
    const bool manifold = q.geometry == PointGeometry::manifold;
    if (manifold && hold > 0 &&
        take_held(*q.hold, q.hold->reference_on_a ? &shp : nullptr, wall_pose, pose, 1, b.scale, b.radius, out)) {
      out.shared = true;
      return;
    }
    fresh_convex_points({box, box_pose, shp, pose, wall_pose, 1, b.scale, b.max_face_area, b.contact_radius,
                         std::numeric_limits<double>::infinity(), b.radius, true},
                        q, hold, out);
    return;
  }
  const Plane plane{n, n.dot(w.centre)};  // the half-space n . x <= n . c
  const std::uint32_t lo = lowest_vertex(shp);
  const double dlo = plane.offset - n.dot(pose.to_world(shp.vertices[lo]));
  if (!(dlo > 0)) return;
  if (q.geometry == PointGeometry::overlap) {
    const VolumeLaw vl = pair_volume_law(q.volume, b.max_face_area, b.contact_radius,
                                         std::numeric_limits<double>::infinity(), b.radius);
    const VolumeContact vc = volume_wall_contact(shp, pose, plane, vl, *q.workspace);
    if (vc.active && vc.area > 0) {
      out.depth = dlo;
      take_volume(vc, vl, n, dlo, out);
      out.couple = -vc.couple;  // the body is A of volume_wall_contact
    }
    return;
  }
  out.depth = dlo;
  const WallContact wc = wall_vertex_contact(shp, pose, plane, lo);
  const int nv = std::min(wc.vertex_count, WallContact::kMaxVertices);
  if (q.geometry == PointGeometry::witness) {
    // The deepest vertex: the gradient of the contact's depth. Where several
    // vertices tie for it to rounding (a face level with the wall), their
    // centre: a subgradient, the same for every order of the vertices.
    const double tie = dlo - 1e-12 * b.radius;
    Vec3 c = Vec3::Zero();
    int ties = 0;
    for (int i = 0; i < nv; ++i)
      if (wc.depths[i] >= tie) c += pose.to_world(shp.vertices[wc.vertices[i]]), ++ties;
    const Vec3 at = ties > 1 ? Vec3(c / ties) : pose.to_world(shp.vertices[lo]);
    out.point[out.count++] = {at, n, n, dlo, 0, 1, kSingleFeature};
    return;
  }
  Vec3 pos[WallContact::kMaxVertices];
  double dep[WallContact::kMaxVertices];
  for (int i = 0; i < nv; ++i) pos[i] = pose.to_world(shp.vertices[wc.vertices[i]]), dep[i] = wc.depths[i];
  int sel[4];
  const int k = reduce_to_four(pos, dep, nv, n, sel);
  out.shared = true;
  for (int i = 0; i < k; ++i) out.point[out.count++] = {pos[sel[i]], n, n, dep[sel[i]], 0, 1, wc.vertices[sel[i]]};
  if (nv > k) {
    std::vector<ContactPoint>& pts = *q.all_points;
    pts.clear();
    for (int i = 0; i < nv; ++i) pts.push_back({pos[i], n, n, dep[i], 0, 1, wc.vertices[i]});
    out.all = pts.data(), out.all_count = nv;
  }
}

using WallFn = void (*)(const WallSolid&, const ContactSide&, ContactQuery&, ContactPoints&);
/// Indexed by the body's kind (ShapeKind: polyhedron, sphere, clump).
constexpr WallFn kWallTable[kShapeKindCount] = {polyhedron_wall, spheres_wall, spheres_wall};

}  // namespace

bool sphere_wall_point(const WallSolid& w, const Vec3& c, double r, ContactPoint& p) {
  if (w.n.dot(c - w.centre) > r) return false;  // beyond the wall's face plane
  const double thick = w.thickness > 0 ? w.thickness : 4 * r;
  return sphere_wall_contact(w, wall_rotation(w), thick, c, r, 0, p);
}

void pair_contact_points(const ContactSide& a, const ContactSide& b, ContactQuery& q, ContactPoints& out) {
  kPairTable[static_cast<int>(a.kind)][static_cast<int>(b.kind)](a, b, q, out);
}

void wall_contact_points(const WallSolid& w, const ContactSide& b, ContactQuery& q, ContactPoints& out) {
  kWallTable[static_cast<int>(b.kind)](w, b, q, out);
}

}  // namespace polydem
