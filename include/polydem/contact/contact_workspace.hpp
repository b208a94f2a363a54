#pragma once
// Per-thread scratch memory of the contact module: one ContactWorkspace per
// thread, passed by the caller to every narrowphase call that needs scratch
// (collide, contact_manifold, exact_overlap, wall_contact, volume_contact).
// It is plain memory with no state carried between calls: any call may use it
// after any other. The vectors grow to the largest pair seen and keep their
// capacity, so after warm-up the calls allocate nothing. Not thread-safe: never
// share one between threads.
#include <cstdint>
#include <vector>

#include "polydem/contact/epa.hpp"
#include "polydem/contact/manifold_point.hpp"

namespace polydem {

/// A convex polyhedron as a list of polygons (the clipper's working form):
/// face f has corners points[offsets[f] .. offsets[f+1]), counter-clockwise
/// seen from outside, and a tag saying whose boundary it lies on (0: body A,
/// 1: body B or the wall).
struct ClipPolyhedron {
  std::vector<Vec3> points;
  std::vector<std::uint32_t> offsets{0};
  std::vector<std::uint8_t> tags;
  void clear() { points.clear(), offsets.assign(1, 0), tags.clear(); }
  std::size_t face_count() const { return tags.size(); }
  bool empty() const { return tags.empty(); }
};

struct ContactWorkspace {
  /// EPA's polytope (fixed capacity, about 30 kB).
  EpaWorkspace epa;
  /// Ping-pong polyhedra of exact_overlap / wall_contact.
  ClipPolyhedron polyhedron[2];
  /// Points of one cutting plane's cap, and their 2-D hull (sorted points, chain).
  struct CapPoint {
    double x, y;
    int index;
  };
  std::vector<Vec3> cap;
  std::vector<CapPoint> cap_sorted, cap_hull;
  /// One shape's vertices placed in the world and their distances to a plane.
  std::vector<Vec3> vertex_position;
  std::vector<double> vertex_distance;
  std::vector<std::uint8_t> vertex_flag;
  /// Ping-pong polygons of the manifold's face clipping, and the kept depths.
  std::vector<Vec3> polygon[2];
  std::vector<double> depth;
  /// Clip labels of each polygon corner (the two planes through it besides
  /// the incident face: previous and next edge), ping-pong with `polygon`,
  /// and the incident face's corners before clipping.
  std::vector<std::uint32_t> polygon_label[2];
  std::vector<Vec3> incident;
  /// Every point of the last contact_manifold() call (ContactManifold::kept
  /// of them), before the reduction to four: the normal law's points.
  std::vector<ManifoldPoint> manifold_points;
};

}  // namespace polydem
