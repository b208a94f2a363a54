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
#include <array>
#include <string>
#include <tuple>
#include <unordered_map>

namespace polydem::detail {
namespace {

using EKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using HullMesh = CGAL::Surface_mesh<EKernel::Point_3>;

/// Point k (0..2) of a triangle of the mesh.
const EKernel::Point_3& pts_of(const HullMesh& mesh, HullMesh::Face_index f, int k) {
  auto h = mesh.halfedge(f);
  for (int i = 0; i < k; ++i) h = mesh.next(h);
  return mesh.point(mesh.target(h));
}

/// Puts a polyhedron in a canonical numbering that depends only on its
/// geometry: vertices in lexicographic order of coordinates, each face loop
/// starting at its smallest vertex, faces sorted. CGAL's hull order depends on
/// internal random state; this makes the output reproducible.
void canonicalize(std::vector<Vec3>& vertices, std::vector<std::vector<int>>& faces) {
  // Vertices inside a merged face belong to no face loop: drop them.
  std::vector<char> used(vertices.size(), 0);
  for (const auto& f : faces)
    for (int v : f) used[v] = 1;
  std::vector<int> compact(vertices.size(), -1);
  std::vector<Vec3> kept;
  for (std::size_t i = 0; i < vertices.size(); ++i)
    if (used[i]) compact[i] = static_cast<int>(kept.size()), kept.push_back(vertices[i]);
  for (auto& f : faces)
    for (int& v : f) v = compact[v];
  vertices = std::move(kept);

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
  if (CGAL::num_faces(mesh) < 4 || !CGAL::is_closed(mesh) || !CGAL::is_triangle_mesh(mesh))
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

  // Region growing from seed triangles taken in a canonical (geometric) order:
  // a neighbour joins when all its vertices lie on the seed's plane (exactly,
  // or within plane_tolerance), so a merged face never drifts from its plane.
  std::vector<HullMesh::Face_index> faces;
  std::vector<std::array<int, 3>> tri(nf);
  for (auto f : mesh.faces()) {
    faces.push_back(f);
    int k = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) tri[findex[f.idx()]][k++] = vindex[v.idx()];
  }
  std::vector<int> seed_order(nf);
  std::iota(seed_order.begin(), seed_order.end(), 0);
  auto key = [&](int f) {
    std::array<std::tuple<double, double, double>, 3> k;
    for (int i = 0; i < 3; ++i) {
      const Vec3& p = out_vertices[tri[f][i]];
      k[i] = {p.x(), p.y(), p.z()};
    }
    std::sort(k.begin(), k.end());
    return k;
  };
  std::sort(seed_order.begin(), seed_order.end(), [&](int a, int b) { return key(a) < key(b); });
  std::vector<int> group(nf, -1);
  std::vector<int> stack;
  for (int seed : seed_order) {
    if (group[seed] >= 0) continue;
    group[seed] = seed;
    const auto& s = tri[seed];
    const EKernel::Point_3& pa = pts_of(mesh, faces[seed], 0);
    const EKernel::Point_3& pb = pts_of(mesh, faces[seed], 1);
    const EKernel::Point_3& pc = pts_of(mesh, faces[seed], 2);
    const Vec3 a = out_vertices[s[0]];
    Vec3 n = (out_vertices[s[1]] - a).cross(out_vertices[s[2]] - a);
    n.normalize();
    auto on_seed_plane = [&](HullMesh::Vertex_index v) {
      if (CGAL::coplanar(pa, pb, pc, mesh.point(v))) return true;
      return plane_tolerance > 0.0 && std::abs(n.dot(out_vertices[vindex[v.idx()]] - a)) <= plane_tolerance;
    };
    stack.assign(1, seed);
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (auto h : CGAL::halfedges_around_face(mesh.halfedge(faces[f]), mesh)) {
        const auto g = mesh.face(mesh.opposite(h));
        const int gi = findex[g.idx()];
        if (group[gi] >= 0) continue;
        bool ok = true;
        for (auto v : CGAL::vertices_around_face(mesh.halfedge(g), mesh)) ok = ok && on_seed_plane(v);
        if (ok) {
          group[gi] = seed;
          stack.push_back(gi);
        }
      }
    }
  }

  // Boundary half-edges of each group, chained into one CCW loop per group.
  std::map<int, std::unordered_map<int, int>> next_in_group;  // group -> (from -> to)
  for (auto h : mesh.halfedges()) {
    if (mesh.is_border(h)) continue;
    const int g = group[findex[mesh.face(h).idx()]];
    const int go = group[findex[mesh.face(mesh.opposite(h)).idx()]];
    if (g == go) continue;
    next_in_group[g][vindex[mesh.source(h).idx()]] = vindex[mesh.target(h).idx()];
  }
  out_faces.clear();
  for (const auto& [g, next] : next_in_group) out_faces.push_back(chain_loop(next, "convex hull face"));
  canonicalize(out_vertices, out_faces);
}

std::vector<int> chain_loop(const std::unordered_map<int, int>& next, const char* what) {
  if (next.empty()) throw std::logic_error(std::string(what) + ": empty boundary");
  std::vector<int> loop;
  const int start = std::min_element(next.begin(), next.end())->first;
  int v = start;
  do {
    loop.push_back(v);
    auto it = next.find(v);
    if (it == next.end() || loop.size() > next.size())
      throw std::logic_error(std::string(what) + ": boundary is not a simple loop");
    v = it->second;
  } while (v != start);
  if (loop.size() != next.size()) throw std::logic_error(std::string(what) + ": boundary has several loops");
  return loop;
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
