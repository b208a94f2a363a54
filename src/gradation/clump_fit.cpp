#include "polydem/gradation/clump_fit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace polydem {

ClumpFit fit_clump(const ConvexShape& shape, int count, int grid) {
  if (count < 1) throw std::invalid_argument("clump sphere count must be >= 1, got " + std::to_string(count));
  if (grid < 2) throw std::invalid_argument("clump sampling grid must be >= 2");
  if (shape.vertices.empty() || shape.face_planes.empty()) throw std::invalid_argument("clump fit needs a polyhedron");
  Vec3 lo = shape.vertices.front(), hi = lo;
  for (const Vec3& v : shape.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Vec3 cell = (hi - lo) / grid;
  std::vector<Vec3> pts;
  std::vector<double> depth;  // distance to the nearest face plane (> 0 inside)
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j)
      for (int k = 0; k < grid; ++k) {
        const Vec3 x = lo + Vec3((i + 0.5) * cell.x(), (j + 0.5) * cell.y(), (k + 0.5) * cell.z());
        double d = INFINITY;
        for (const Plane& p : shape.face_planes) d = std::min(d, -p.signed_distance(x));
        if (d > 0) pts.push_back(x), depth.push_back(d);
      }
  ClumpFit fit;
  if (pts.empty()) return fit;
  // gap[i]: distance from sample i to the union of the chosen spheres (< 0 inside).
  std::vector<double> gap(pts.size(), INFINITY);
  for (int s = 0; s < count; ++s) {
    // Score: the inscribed radius, limited to twice the gap, so that a new
    // sphere overlaps the chosen ones by at most half its radius.
    std::size_t best = pts.size();
    double best_score = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (!(gap[i] > 0)) continue;
      const double score = std::min(depth[i], 2 * gap[i]);
      if (score > best_score) best_score = score, best = i;
    }
    if (best == pts.size()) break;  // every sample covered
    const ClumpSphere sphere{pts[best], depth[best]};
    fit.spheres.push_back(sphere);
    for (std::size_t i = 0; i < pts.size(); ++i) gap[i] = std::min(gap[i], (pts[i] - sphere.centre).norm() - sphere.radius);
  }
  std::size_t covered = 0;
  for (double g : gap) covered += g <= 0;
  fit.coverage = static_cast<double>(covered) / pts.size();
  return fit;
}

}  // namespace polydem
