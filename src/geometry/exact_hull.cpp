// The CGAL convex hull behind ExactPolyhedron::hull and
// ConvexShape::from_points: exact predicates on double input, triangles merged
// into polygonal faces, output numbered canonically.
#include "exact_hull.hpp"

#include "polydem/geometry/convex_shape.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

namespace polydem::detail {
namespace {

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

}  // namespace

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

}  // namespace polydem::detail

namespace polydem {

// ---------------------------------------------------------------------------
// ConvexShape::from_points lives here because it needs the CGAL hull.

ConvexShape ConvexShape::from_points(std::span<const Vec3> points, double plane_tolerance) {
  ConvexShape s;
  std::vector<std::vector<int>> faces;
  detail::hull_faces(points, plane_tolerance, s.vertices, faces);
  for (const auto& f : faces) {
    for (int v : f) s.face_vertices.push_back(static_cast<std::uint32_t>(v));
    s.face_offsets.push_back(static_cast<std::uint32_t>(s.face_vertices.size()));
  }
  s.finalize();
  return s;
}

}  // namespace polydem
