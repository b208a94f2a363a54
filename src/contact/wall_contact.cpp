#include "polydem/contact/wall_contact.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "polyhedron_clip.hpp"

namespace polydem {

namespace {

// All vertices, in index order (the definition).
WallContact scan_vertices(const ConvexShape& shape, const Pose& pose, const Vec3& nb, double off) {
  WallContact c;
  c.max_depth = -INFINITY;
  std::uint32_t deepest = 0;
  for (std::uint32_t v = 0; v < shape.vertex_count(); ++v) {
    const double d = off - nb.dot(shape.vertices[v]);
    if (d > c.max_depth) c.max_depth = d, deepest = v;
    if (d > 0) {
      if (c.vertex_count < WallContact::kMaxVertices) c.vertices[c.vertex_count] = v, c.depths[c.vertex_count] = d;
      ++c.vertex_count;
    }
  }
  c.deepest_point = pose.to_world(shape.vertices[deepest]);
  return c;
}

}  // namespace

WallContact wall_vertex_contact(const ConvexShape& shape, const Pose& pose, const Plane& wall, std::uint32_t hint) {
  // In the body frame: one rotation of the normal instead of one per vertex.
  const Vec3 nb = pose.direction_to_body(wall.normal);
  const double off = wall.offset - wall.normal.dot(pose.position);
  const std::size_t n = shape.vertex_count();
  constexpr std::size_t kMaxShape = 4096, kMaxVisit = 256;
  if (n <= 32 || n > kMaxShape || shape.adjacency_offsets.size() != n + 1) return scan_vertices(shape, pose, nb, off);
  // Walk the vertex graph from the deepest vertex (support along -nb) through
  // the vertices with depth > -tau. The vertices whose exact depth exceeds
  // -tau / 2 form a connected set (a half-space of a convex polyhedron) that
  // holds every vertex of computed depth > 0 and lies inside the walk, since
  // the depths' rounding (and the shape's convexity tolerance, 1e-12 of its
  // size) is far below tau; so the walk finds them all. Their
  // order by index and the first maximum reproduce the scan bit for bit.
  const std::uint32_t start = shape.support(-nb, hint);
  const double d0 = off - nb.dot(shape.vertices[start]);
  if (!(d0 > 0)) return scan_vertices(shape, pose, nb, off);
  const double tau = 1e-9 * (shape.bounding_radius + std::abs(off));
  const std::size_t words = (n + 63) / 64;
  std::uint64_t seen[kMaxShape / 64], below[kMaxShape / 64];
  std::fill(seen, seen + words, 0);
  std::fill(below, below + words, 0);
  std::uint32_t visit[kMaxVisit];
  std::size_t head = 0, tail = 0;
  visit[tail++] = start, seen[start >> 6] |= 1ull << (start & 63);
  while (head < tail) {
    const std::uint32_t v = visit[head++];
    if (off - nb.dot(shape.vertices[v]) > 0) below[v >> 6] |= 1ull << (v & 63);
    for (const std::uint32_t w : shape.neighbours(v)) {
      if (seen[w >> 6] & (1ull << (w & 63))) continue;
      seen[w >> 6] |= 1ull << (w & 63);
      if (!(off - nb.dot(shape.vertices[w]) > -tau)) continue;
      if (tail == kMaxVisit) return scan_vertices(shape, pose, nb, off);
      visit[tail++] = w;
    }
  }
  // The vertices below in index order (the bits), their depths as the scan computes them.
  WallContact c;
  c.max_depth = -INFINITY;
  std::uint32_t deepest = 0;
  for (std::size_t k = 0; k < words; ++k)
    for (std::uint64_t bits = below[k]; bits; bits &= bits - 1) {
      const std::uint32_t v = static_cast<std::uint32_t>(64 * k + static_cast<std::size_t>(std::countr_zero(bits)));
      const double d = off - nb.dot(shape.vertices[v]);
      if (d > c.max_depth) c.max_depth = d, deepest = v;
      if (c.vertex_count < WallContact::kMaxVertices) c.vertices[c.vertex_count] = v, c.depths[c.vertex_count] = d;
      ++c.vertex_count;
    }
  c.deepest_point = pose.to_world(shape.vertices[deepest]);
  return c;
}

WallContact wall_contact(const ConvexShape& shape, const Pose& pose, const Plane& wall, ContactWorkspace& ws) {
  WallContact c = wall_vertex_contact(shape, pose, wall);
  if (c.max_depth <= 0) return c;
  ClipPolyhedron& in = ws.polyhedron[0];
  ClipPolyhedron& out = ws.polyhedron[1];
  // Clip in the body frame (vertices as stored), keeping the part inside the
  // wall: nb . x <= off.
  const Vec3 nb = pose.direction_to_body(wall.normal);
  const double off = wall.offset - wall.normal.dot(pose.position);
  detail::load(shape, Mat3::Identity(), Vec3::Zero(), 0, in);
  const ClipPolyhedron* p = &in;
  const double tol = detail::kOnPlaneTolerance * (shape.bounding_radius + std::abs(off));
  if (detail::clip(in, nb, off, tol, 1, out, ws)) p = &out;
  const detail::Moments m = detail::moments(*p);
  c.volume = m.volume;
  c.centroid = pose.to_world(m.centroid);
  c.section_area = m.area_vector[1].norm();
  return c;
}

}  // namespace polydem
