// Exact convex polyhedra: construction, half-space clipping and mass
// properties in exact rational arithmetic (CGAL::Exact_rational, GMP), and the
// CGAL convex hull used to build simulation shapes. This and its sibling
// exact_*.cpp files are the only translation units that include CGAL.
#include "polydem/geometry/exact_polyhedron.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace polydem {
namespace {

using FT = CGAL::Exact_rational;

struct EPoint {
  FT x, y, z;
};

EPoint to_exact(const Vec3& v) { return {FT(v.x()), FT(v.y()), FT(v.z())}; }

EPoint sub(const EPoint& a, const EPoint& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
FT dot(const EPoint& a, const EPoint& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
EPoint cross(const EPoint& a, const EPoint& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// Correctly rounded (to nearest, ties to even) conversion to double.
double round_nearest(const FT& x) {
  const std::pair<double, double> iv = CGAL::to_interval(x);
  if (iv.first == iv.second) return iv.first;
  const FT mid = (FT(iv.first) + FT(iv.second)) / 2;
  const CGAL::Comparison_result c = CGAL::compare(x, mid);
  if (c == CGAL::SMALLER) return iv.first;
  if (c == CGAL::LARGER) return iv.second;
  int e = 0;
  const double m = std::frexp(iv.first, &e);
  const auto mantissa = static_cast<long long>(std::ldexp(m, 53));
  return (mantissa % 2 == 0) ? iv.first : iv.second;
}

using EKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using HullMesh = CGAL::Surface_mesh<EKernel::Point_3>;

/// Union-find over faces.
struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

/// Puts a polyhedron in a canonical numbering that depends only on its
/// geometry: vertices in lexicographic order of coordinates, each face loop
/// starting at its smallest vertex, faces sorted. CGAL's hull order depends on
/// internal random state; this makes the output reproducible.
void canonicalize(std::vector<Vec3>& vertices, std::vector<std::vector<int>>& faces) {
  std::vector<int> order(vertices.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const Vec3 &p = vertices[a], &q = vertices[b];
    return std::tie(p.x(), p.y(), p.z()) < std::tie(q.x(), q.y(), q.z());
  });
  std::vector<int> rank(vertices.size());
  std::vector<Vec3> sorted(vertices.size());
  for (std::size_t i = 0; i < order.size(); ++i) rank[order[i]] = static_cast<int>(i), sorted[i] = vertices[order[i]];
  vertices = std::move(sorted);
  for (auto& f : faces) {
    for (int& v : f) v = rank[v];
    std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
  }
  std::sort(faces.begin(), faces.end());
}

/// Convex hull of points as polygonal faces: triangles of the CGAL hull (exact
/// predicates on the double input) merged with their neighbours when the
/// neighbour's far vertex is within `plane_tolerance` of the triangle's plane
/// (0: exactly coplanar, decided by an exact orientation predicate).
void hull_faces(std::span<const Vec3> points, double plane_tolerance, std::vector<Vec3>& out_vertices,
                std::vector<std::vector<int>>& out_faces) {
  std::vector<EKernel::Point_3> pts;
  pts.reserve(points.size());
  for (const Vec3& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("convex hull: non-finite input point");
    pts.emplace_back(p.x(), p.y(), p.z());
  }
  if (pts.size() < 4) throw std::invalid_argument("convex hull: fewer than 4 points");
  HullMesh mesh;
  CGAL::convex_hull_3(pts.begin(), pts.end(), mesh);
  if (CGAL::num_faces(mesh) < 4 || !CGAL::is_triangle_mesh(mesh))
    throw std::invalid_argument("convex hull: input points are not full-dimensional");

  // Dense vertex numbering (in CGAL's order, deterministic for the same input).
  std::vector<int> vindex(mesh.number_of_vertices() + mesh.number_of_removed_vertices(), -1);
  out_vertices.clear();
  for (auto v : mesh.vertices()) {
    vindex[v.idx()] = static_cast<int>(out_vertices.size());
    const auto& p = mesh.point(v);
    out_vertices.emplace_back(p.x(), p.y(), p.z());
  }
  std::vector<int> findex(mesh.number_of_faces() + mesh.number_of_removed_faces(), -1);
  int nf = 0;
  for (auto f : mesh.faces()) findex[f.idx()] = nf++;

  DisjointSets groups(nf);
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge(e);
    const auto o = mesh.opposite(h);
    const auto& a = mesh.point(mesh.source(h));
    const auto& b = mesh.point(mesh.target(h));
    const auto& c = mesh.point(mesh.target(mesh.next(h)));
    const auto& d = mesh.point(mesh.target(mesh.next(o)));
    bool merge;
    if (plane_tolerance <= 0.0) {
      merge = CGAL::coplanar(a, b, c, d);
    } else {
      const Vec3 pa(a.x(), a.y(), a.z()), pb(b.x(), b.y(), b.z()), pc(c.x(), c.y(), c.z()),
          pd(d.x(), d.y(), d.z());
      const Vec3 n = (pb - pa).cross(pc - pa);
      const Vec3 m = (pa - pb).cross(pd - pb);
      const double nn = n.norm(), mn = m.norm();
      merge = CGAL::coplanar(a, b, c, d) ||
              (nn > 0 && mn > 0 && std::abs(n.dot(pd - pa)) / nn <= plane_tolerance &&
               std::abs(m.dot(pc - pb)) / mn <= plane_tolerance);
    }
    if (merge) groups.unite(findex[mesh.face(h).idx()], findex[mesh.face(o).idx()]);
  }

  // Boundary half-edges of each group, chained into one CCW loop per group.
  std::map<int, std::unordered_map<int, int>> next_in_group;  // group -> (from -> to)
  for (auto h : mesh.halfedges()) {
    if (mesh.is_border(h)) continue;
    const int g = groups.find(findex[mesh.face(h).idx()]);
    const int go = groups.find(findex[mesh.face(mesh.opposite(h)).idx()]);
    if (g == go) continue;
    next_in_group[g][vindex[mesh.source(h).idx()]] = vindex[mesh.target(h).idx()];
  }
  out_faces.clear();
  for (auto& [g, next] : next_in_group) {
    std::vector<int> loop;
    const int start = std::min_element(next.begin(), next.end())->first;
    int v = start;
    do {
      loop.push_back(v);
      auto it = next.find(v);
      if (it == next.end() || loop.size() > next.size())
        throw std::logic_error("convex hull: face boundary is not a simple loop");
      v = it->second;
    } while (v != start);
    if (loop.size() != next.size()) throw std::logic_error("convex hull: face with several boundary loops");
    out_faces.push_back(std::move(loop));
  }
  canonicalize(out_vertices, out_faces);
}

}  // namespace

// ---------------------------------------------------------------------------
// ExactPolyhedron

struct ExactPolyhedron::Impl {
  std::vector<EPoint> vertices;
  std::vector<std::vector<int>> faces;  // CCW seen from outside

  void compact() {
    std::vector<int> remap(vertices.size(), -1);
    std::vector<EPoint> kept;
    for (auto& f : faces)
      for (int& v : f) {
        if (remap[v] < 0) {
          remap[v] = static_cast<int>(kept.size());
          kept.push_back(vertices[v]);
        }
        v = remap[v];
      }
    vertices = std::move(kept);
  }
};

ExactPolyhedron::ExactPolyhedron() : impl_(std::make_unique<Impl>()) {}
ExactPolyhedron::~ExactPolyhedron() = default;
ExactPolyhedron::ExactPolyhedron(const ExactPolyhedron& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
ExactPolyhedron& ExactPolyhedron::operator=(const ExactPolyhedron& o) {
  if (this != &o) *impl_ = *o.impl_;
  return *this;
}
ExactPolyhedron::ExactPolyhedron(ExactPolyhedron&&) noexcept = default;
ExactPolyhedron& ExactPolyhedron::operator=(ExactPolyhedron&&) noexcept = default;

ExactPolyhedron ExactPolyhedron::hull(std::span<const Vec3> points) {
  std::vector<Vec3> verts;
  std::vector<std::vector<int>> faces;
  hull_faces(points, 0.0, verts, faces);
  ExactPolyhedron p;
  p.impl_->vertices.reserve(verts.size());
  for (const Vec3& v : verts) p.impl_->vertices.push_back(to_exact(v));
  p.impl_->faces = std::move(faces);
  return p;
}

ExactPolyhedron ExactPolyhedron::from_faces(std::span<const Vec3> vertices,
                                            std::span<const std::vector<int>> faces) {
  ExactPolyhedron p;
  for (const Vec3& v : vertices) {
    if (!v.allFinite()) throw std::invalid_argument("polyhedron: non-finite vertex");
    p.impl_->vertices.push_back(to_exact(v));
  }
  for (const auto& f : faces) {
    if (f.size() < 3) throw std::invalid_argument("polyhedron: face with fewer than 3 vertices");
    for (int v : f)
      if (v < 0 || static_cast<std::size_t>(v) >= vertices.size())
        throw std::invalid_argument("polyhedron: face refers to vertex " + std::to_string(v) +
                                    " of " + std::to_string(vertices.size()));
  }
  p.impl_->faces.assign(faces.begin(), faces.end());
  if (!p.is_valid_exact()) throw std::invalid_argument("polyhedron: not closed, convex and outward-oriented");
  return p;
}

bool ExactPolyhedron::empty() const { return impl_->faces.empty(); }
std::size_t ExactPolyhedron::vertex_count() const { return impl_->vertices.size(); }
std::size_t ExactPolyhedron::face_count() const { return impl_->faces.size(); }

bool ExactPolyhedron::clip(const HalfSpace& h) {
  if (!h.normal.allFinite() || !std::isfinite(h.offset) || h.normal.isZero())
    throw std::invalid_argument("clip: half-space must have a finite non-zero normal and finite offset");
  Impl& m = *impl_;
  const EPoint n = to_exact(h.normal);
  const FT d(h.offset);

  const std::size_t nv = m.vertices.size();
  std::vector<FT> dist(nv);
  std::vector<int> side(nv);
  bool any_out = false, any_in = false;
  for (std::size_t i = 0; i < nv; ++i) {
    dist[i] = dot(n, m.vertices[i]) - d;
    side[i] = CGAL::sign(dist[i]);
    any_out |= side[i] > 0;
    any_in |= side[i] < 0;
  }
  if (!any_out) return false;
  if (!any_in) throw std::domain_error("clip: the half-space leaves nothing of the polyhedron");

  // New vertex on each crossing edge, shared by the two faces of the edge.
  std::map<std::pair<int, int>, int> edge_vertex;
  auto crossing = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    auto [it, inserted] = edge_vertex.try_emplace(key, 0);
    if (inserted) {
      const EPoint& pa = m.vertices[a];
      const EPoint& pb = m.vertices[b];
      const FT t = dist[a] / (dist[a] - dist[b]);
      m.vertices.push_back({pa.x + t * (pb.x - pa.x), pa.y + t * (pb.y - pa.y), pa.z + t * (pb.z - pa.z)});
      it->second = static_cast<int>(m.vertices.size()) - 1;
    }
    return it->second;
  };
  auto on_plane = [&](int v) { return static_cast<std::size_t>(v) >= nv || side[v] == 0; };

  std::vector<std::vector<int>> faces;
  faces.reserve(m.faces.size() + 1);
  std::unordered_map<int, int> cap_next;  // cap boundary, CCW seen along +n
  for (const auto& f : m.faces) {
    std::vector<int> out;
    out.reserve(f.size() + 2);
    const std::size_t k = f.size();
    for (std::size_t i = 0; i < k; ++i) {
      const int a = f[i], b = f[(i + 1) % k];
      if (side[a] <= 0) out.push_back(a);
      if ((side[a] < 0 && side[b] > 0) || (side[a] > 0 && side[b] < 0)) out.push_back(crossing(a, b));
    }
    if (out.size() < 3) continue;
    const std::size_t ko = out.size();
    for (std::size_t i = 0; i < ko; ++i) {
      const int a = out[i], b = out[(i + 1) % ko];
      if (on_plane(a) && on_plane(b)) cap_next[b] = a;
    }
    faces.push_back(std::move(out));
  }
  if (cap_next.size() < 3) throw std::logic_error("clip: degenerate cap face");
  std::vector<int> cap;
  const int start = std::min_element(cap_next.begin(), cap_next.end())->first;
  int v = start;
  do {
    cap.push_back(v);
    auto it = cap_next.find(v);
    if (it == cap_next.end() || cap.size() > cap_next.size()) throw std::logic_error("clip: open cap boundary");
    v = it->second;
  } while (v != start);
  if (cap.size() != cap_next.size()) throw std::logic_error("clip: cap boundary is not one loop");
  faces.push_back(std::move(cap));
  m.faces = std::move(faces);
  m.compact();
  return true;
}

MassProperties ExactPolyhedron::mass_properties(double scale) const {
  const Impl& m = *impl_;
  if (m.faces.empty()) throw std::logic_error("mass properties of an empty polyhedron");
  // Tetrahedra from a reference vertex (keeps the numbers small) to each fan
  // triangle; the sums carry a factor D = det[a b c] that is divided out once.
  const EPoint& o = m.vertices[m.faces.front().front()];
  FT vol6(0);                  // sum D
  FT first[3] = {0, 0, 0};     // sum D (a + b + c)
  FT second[6] = {0, 0, 0, 0, 0, 0};  // sum D (a_i a_j + b_i b_j + c_i c_j + s_i s_j): xx yy zz xy yz zx
  for (const auto& f : m.faces) {
    const EPoint a = sub(m.vertices[f[0]], o);
    for (std::size_t i = 1; i + 1 < f.size(); ++i) {
      const EPoint b = sub(m.vertices[f[i]], o);
      const EPoint c = sub(m.vertices[f[i + 1]], o);
      const FT D = dot(a, cross(b, c));
      if (CGAL::is_zero(D)) continue;
      const EPoint s{a.x + b.x + c.x, a.y + b.y + c.y, a.z + b.z + c.z};
      vol6 += D;
      first[0] += D * s.x;
      first[1] += D * s.y;
      first[2] += D * s.z;
      second[0] += D * (a.x * a.x + b.x * b.x + c.x * c.x + s.x * s.x);
      second[1] += D * (a.y * a.y + b.y * b.y + c.y * c.y + s.y * s.y);
      second[2] += D * (a.z * a.z + b.z * b.z + c.z * c.z + s.z * s.z);
      second[3] += D * (a.x * a.y + b.x * b.y + c.x * c.y + s.x * s.y);
      second[4] += D * (a.y * a.z + b.y * b.z + c.y * c.z + s.y * s.z);
      second[5] += D * (a.z * a.x + b.z * b.x + c.z * c.x + s.z * s.x);
    }
  }
  // Scaling by k multiplies D by k^3 and every coordinate by k.
  const FT k(scale), k2 = k * k, k3 = k2 * k, k5 = k3 * k2;
  vol6 *= k3;
  for (FT& f : first) f *= k3 * k;
  for (FT& s : second) s *= k5;
  // V = vol6 / 6; first moment = first / 24; second moment = second / 120.
  const FT V = vol6 / 6;
  const FT cx = first[0] / (4 * vol6), cy = first[1] / (4 * vol6), cz = first[2] / (4 * vol6);
  // Central second moments C_ij = M_ij - V c_i c_j.
  const FT Cxx = second[0] / 120 - V * cx * cx;
  const FT Cyy = second[1] / 120 - V * cy * cy;
  const FT Czz = second[2] / 120 - V * cz * cz;
  const FT Cxy = second[3] / 120 - V * cx * cy;
  const FT Cyz = second[4] / 120 - V * cy * cz;
  const FT Czx = second[5] / 120 - V * cz * cx;

  MassProperties p;
  p.volume = round_nearest(V);
  p.centroid = Vec3(round_nearest(cx + k * o.x), round_nearest(cy + k * o.y), round_nearest(cz + k * o.z));
  p.inertia(0, 0) = round_nearest(Cyy + Czz);
  p.inertia(1, 1) = round_nearest(Czz + Cxx);
  p.inertia(2, 2) = round_nearest(Cxx + Cyy);
  p.inertia(0, 1) = p.inertia(1, 0) = round_nearest(-Cxy);
  p.inertia(1, 2) = p.inertia(2, 1) = round_nearest(-Cyz);
  p.inertia(2, 0) = p.inertia(0, 2) = round_nearest(-Czx);
  compute_principal_frame(p);
  return p;
}

std::vector<Vec3> ExactPolyhedron::rounded_vertices(const Vec3& origin, const Mat3& axes, double scale) const {
  const EPoint eo = to_exact(origin);
  const FT k(scale);
  std::vector<Vec3> out;
  out.reserve(impl_->vertices.size());
  const bool identity = axes == Mat3::Identity();
  for (const EPoint& v : impl_->vertices) {
    const Vec3 r(round_nearest(k * v.x - eo.x), round_nearest(k * v.y - eo.y), round_nearest(k * v.z - eo.z));
    out.push_back(identity ? r : Vec3(axes.transpose() * r));
  }
  return out;
}

std::vector<std::vector<int>> ExactPolyhedron::faces() const { return impl_->faces; }

bool ExactPolyhedron::is_valid_exact() const {
  const Impl& m = *impl_;
  if (m.faces.size() < 4) return false;
  // Closed: every directed edge has its reverse exactly once.
  std::map<std::pair<int, int>, int> edges;
  for (const auto& f : m.faces)
    for (std::size_t i = 0; i < f.size(); ++i) ++edges[{f[i], f[(i + 1) % f.size()]}];
  for (const auto& [e, count] : edges) {
    if (count != 1) return false;
    auto it = edges.find({e.second, e.first});
    if (it == edges.end() || it->second != 1) return false;
  }
  // Convex and outward: every vertex lies on or below every face plane, with
  // the face plane from Newell's normal of the (exactly planar) face.
  for (const auto& f : m.faces) {
    EPoint nrm{0, 0, 0};
    for (std::size_t i = 0; i < f.size(); ++i) {
      const EPoint c = cross(m.vertices[f[i]], m.vertices[f[(i + 1) % f.size()]]);
      nrm.x += c.x, nrm.y += c.y, nrm.z += c.z;
    }
    if (CGAL::is_zero(nrm.x) && CGAL::is_zero(nrm.y) && CGAL::is_zero(nrm.z)) return false;
    const FT off = dot(nrm, m.vertices[f[0]]);
    for (int v : f)
      if (dot(nrm, m.vertices[v]) != off) return false;  // planar
    bool strictly_below = false;
    for (const EPoint& v : m.vertices) {
      const int s = CGAL::sign(dot(nrm, v) - off);
      if (s > 0) return false;
      strictly_below |= s < 0;
    }
    if (!strictly_below) return false;
  }
  return true;
}

ConvexShape ExactPolyhedron::to_convex_shape(const MassProperties& props, const ShapeCleanup& cleanup,
                                             ShapeConversionReport* report, double scale) const {
  std::vector<Vec3> pts = rounded_vertices(props.centroid, props.principal_axes, scale);
  double radius = 0.0;
  for (const Vec3& p : pts) radius = std::max(radius, p.norm());
  // Weld vertices closer than the tolerance (relative to size), keeping the
  // first of each cluster in a deterministic order.
  const double weld = cleanup.weld_tolerance * radius;
  std::vector<Vec3> kept;
  kept.reserve(pts.size());
  for (const Vec3& p : pts) {
    bool close = false;
    for (const Vec3& q : kept)
      if ((p - q).squaredNorm() <= weld * weld) {
        close = true;
        break;
      }
    if (!close) kept.push_back(p);
  }
  ConvexShape shape = ConvexShape::from_points(kept, cleanup.coplanar_tolerance * radius);
  if (report) {
    report->exact_vertices = impl_->vertices.size();
    report->shape_vertices = shape.vertex_count();
    report->shape_faces = shape.face_count();
    report->relative_volume_change = (shape.volume() - props.volume) / props.volume;
  }
  return shape;
}

// ---------------------------------------------------------------------------
// ConvexShape::from_points lives here because it needs the CGAL hull.

ConvexShape ConvexShape::from_points(std::span<const Vec3> points, double plane_tolerance) {
  ConvexShape s;
  std::vector<std::vector<int>> faces;
  hull_faces(points, plane_tolerance, s.vertices, faces);
  for (const auto& f : faces) {
    for (int v : f) s.face_vertices.push_back(static_cast<std::uint32_t>(v));
    s.face_offsets.push_back(static_cast<std::uint32_t>(s.face_vertices.size()));
  }
  s.finalize();
  return s;
}

}  // namespace polydem
