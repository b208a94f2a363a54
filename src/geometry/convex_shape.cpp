#include "polydem/geometry/convex_shape.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace polydem {

void ConvexShape::compute_normal_data() {
  const std::size_t nf = face_planes.size();
  normal_soa.resize(3 * nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) normal_soa[k * nf + f] = face_planes[f].normal[k];
  // Nearest other normal of each face: a sweep over the normals sorted by x,
  // stopping once the x gap alone exceeds the nearest distance found.
  std::vector<std::uint32_t> order(nf);
  for (std::uint32_t f = 0; f < nf; ++f) order[f] = f;
  std::sort(order.begin(), order.end(), [&](std::uint32_t i, std::uint32_t j) {
    return face_planes[i].normal.x() < face_planes[j].normal.x() || (face_planes[i].normal.x() == face_planes[j].normal.x() && i < j);
  });
  std::vector<double> best(nf, INFINITY);  // squared distance to the nearest other normal
  for (std::size_t p = 0; p < nf; ++p) {
    const std::uint32_t fp = order[p];
    const Vec3& np = face_planes[fp].normal;
    auto visit = [&](std::size_t q) {
      const Vec3& nq = face_planes[order[q]].normal;
      const double dx = nq.x() - np.x();
      if (dx * dx >= best[fp]) return false;  // every normal beyond q is at least as far in x
      best[fp] = std::min(best[fp], (nq - np).squaredNorm());
      return true;
    };
    for (std::size_t q = p + 1; q < nf && visit(q); ++q) {}
    for (std::size_t q = p; q-- > 0 && visit(q);) {}
  }
  normal_radius.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) normal_radius[f] = std::isfinite(best[f]) ? 0.5 * std::sqrt(best[f]) : 0.0;
}

void ConvexShape::finalize() {
  const std::size_t nf = face_offsets.size() - 1;
  face_planes.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const auto fv = face(f);
    // Newell's method: robust normal of a (nearly) planar polygon.
    Vec3 n = Vec3::Zero(), centre = Vec3::Zero();
    for (std::size_t i = 0; i < fv.size(); ++i) {
      const Vec3& a = vertices[fv[i]];
      const Vec3& b = vertices[fv[(i + 1) % fv.size()]];
      n += a.cross(b);
      centre += a;
    }
    centre /= static_cast<double>(fv.size());
    const double len = n.norm();
    face_planes[f].normal = len > 0 ? Vec3(n / len) : Vec3::UnitZ();
    // Offset through the farthest vertex keeps every vertex on the inner side.
    double off = -INFINITY;
    for (std::uint32_t v : fv) off = std::max(off, face_planes[f].normal.dot(vertices[v]));
    face_planes[f].offset = off;
  }
  compute_normal_data();
  // Vertex adjacency from face edges (each undirected edge once per side).
  std::vector<std::vector<std::uint32_t>> nbr(vertices.size());
  for (std::size_t f = 0; f < nf; ++f) {
    const auto fv = face(f);
    for (std::size_t i = 0; i < fv.size(); ++i) nbr[fv[i]].push_back(fv[(i + 1) % fv.size()]);
  }
  adjacency_offsets.assign(1, 0);
  adjacency.clear();
  for (auto& list : nbr) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    adjacency.insert(adjacency.end(), list.begin(), list.end());
    adjacency_offsets.push_back(static_cast<std::uint32_t>(adjacency.size()));
  }
  bounding_radius = 0.0;
  for (const Vec3& v : vertices) bounding_radius = std::max(bounding_radius, v.norm());
}

std::uint32_t ConvexShape::support(const Vec3& d, std::uint32_t hint) const {
  const std::size_t n = vertices.size();
  if (n == 0) return 0;
  if (n <= 24 || hint >= n) {
    std::uint32_t best = 0;
    double best_dot = vertices[0].dot(d);
    for (std::uint32_t i = 1; i < n; ++i) {
      const double s = vertices[i].dot(d);
      if (s > best_dot) best_dot = s, best = i;
    }
    return best;
  }
  std::uint32_t cur = hint;
  double cur_dot = vertices[cur].dot(d);
  for (;;) {
    std::uint32_t next = cur;
    for (std::uint32_t k = adjacency_offsets[cur]; k < adjacency_offsets[cur + 1]; ++k) {
      const std::uint32_t v = adjacency[k];
      const double s = vertices[v].dot(d);
      if (s > cur_dot) cur_dot = s, next = v;
    }
    if (next == cur) return cur;
    cur = next;
  }
}

bool ConvexShape::is_valid(std::string* why, double tolerance) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (vertices.size() < 4) return fail("fewer than 4 vertices");
  if (face_offsets.empty() || face_offsets.front() != 0 || face_offsets.back() != face_vertices.size())
    return fail("face offsets do not cover the face vertex list");
  if (face_planes.size() + 1 != face_offsets.size()) return fail("face plane count differs from face count");
  double r = 0.0;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (!vertices[i].allFinite()) return fail("vertex " + std::to_string(i) + " is not finite");
    r = std::max(r, vertices[i].norm());
  }
  const double tol = tolerance * std::max(r, 1e-300);
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (std::size_t f = 0; f < face_count(); ++f) {
    if (face_offsets[f + 1] < face_offsets[f] + 3) return fail("face " + std::to_string(f) + " has fewer than 3 vertices");
    for (std::uint32_t v : face(f))
      if (v >= vertices.size()) return fail("face " + std::to_string(f) + " refers to a missing vertex");
    const auto fv = face(f);
    for (std::size_t i = 0; i < fv.size(); ++i) ++edges[{fv[i], fv[(i + 1) % fv.size()]}];
  }
  for (const auto& [e, c] : edges) {
    if (c != 1) return fail("edge used twice in the same direction (inconsistent orientation)");
    if (!edges.count({e.second, e.first})) return fail("open edge: the surface is not closed");
  }
  const std::size_t V = vertices.size(), E = edges.size() / 2, F = face_count();
  if (V + F != E + 2) return fail("Euler characteristic is not 2");
  for (std::size_t f = 0; f < F; ++f) {
    const Plane& p = face_planes[f];
    if (!p.normal.allFinite() || !std::isfinite(p.offset)) return fail("face " + std::to_string(f) + " plane is not finite");
    if (std::abs(p.normal.norm() - 1.0) > 1e-9) return fail("face " + std::to_string(f) + " normal is not unit");
    for (std::uint32_t v : face(f))
      if (std::abs(p.signed_distance(vertices[v])) > tol)
        return fail("face " + std::to_string(f) + " is not planar");
    for (std::size_t v = 0; v < V; ++v)
      if (p.signed_distance(vertices[v]) > tol) {
        std::ostringstream os;
        os << "not convex or faces not outward: vertex " << v << " lies " << p.signed_distance(vertices[v])
           << " m outside face " << f;
        return fail(os.str());
      }
  }
  if (!(volume() > 0)) return fail("volume is not positive (inward faces)");
  return true;
}

double ConvexShape::volume() const {
  double v6 = 0.0;
  for (std::size_t f = 0; f < face_count(); ++f) {
    const auto fv = face(f);
    const Vec3& a = vertices[fv[0]];
    for (std::size_t i = 1; i + 1 < fv.size(); ++i) v6 += a.dot(vertices[fv[i]].cross(vertices[fv[i + 1]]));
  }
  return v6 / 6.0;
}

double ConvexShape::surface_area() const {
  double area2 = 0.0;
  for (std::size_t f = 0; f < face_count(); ++f) {
    const auto fv = face(f);
    const Vec3& a = vertices[fv[0]];
    for (std::size_t i = 1; i + 1 < fv.size(); ++i)
      area2 += (vertices[fv[i]] - a).cross(vertices[fv[i + 1]] - a).norm();
  }
  return area2 / 2.0;
}

}  // namespace polydem
