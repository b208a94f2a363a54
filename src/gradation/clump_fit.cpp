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
  std::vector<char> covered(pts.size(), 0);
  std::size_t n_covered = 0;
  for (int s = 0; s < count && n_covered < pts.size(); ++s) {
    std::size_t best = pts.size();
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (!covered[i] && (best == pts.size() || depth[i] > depth[best])) best = i;
    const ClumpSphere sphere{pts[best], depth[best]};
    fit.spheres.push_back(sphere);
    const double r2 = sphere.radius * sphere.radius;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (!covered[i] && ((pts[i] - sphere.centre).squaredNorm() <= r2 || i == best)) covered[i] = 1, ++n_covered;
  }
  fit.coverage = static_cast<double>(n_covered) / pts.size();
  return fit;
}

}  // namespace polydem
