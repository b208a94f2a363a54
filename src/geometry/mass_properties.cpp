#include "polydem/geometry/mass_properties.hpp"

#include <Eigen/Eigenvalues>

#include "polydem/geometry/convex_shape.hpp"
#include "polydem/geometry/exact_polyhedron.hpp"

namespace polydem {

void compute_principal_frame(MassProperties& p) {
  Eigen::SelfAdjointEigenSolver<Mat3> eig(p.inertia);
  p.principal_moments = eig.eigenvalues();
  Mat3 axes = eig.eigenvectors();
  // Deterministic signs: the largest-magnitude component of each axis is
  // positive, then the third axis is fixed by right-handedness.
  for (int c = 0; c < 2; ++c) {
    Eigen::Index i;
    axes.col(c).cwiseAbs().maxCoeff(&i);
    if (axes(i, c) < 0) axes.col(c) = -axes.col(c);
  }
  axes.col(2) = axes.col(0).cross(axes.col(1)).normalized();
  p.principal_axes = axes;
}

MassProperties mass_properties(const ConvexShape& s) {
  double vol6 = 0.0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();
  const Vec3 o = s.vertices.empty() ? Vec3::Zero() : s.vertices.front();
  for (std::size_t f = 0; f < s.face_count(); ++f) {
    const auto fv = s.face(f);
    const Vec3 a = s.vertices[fv[0]] - o;
    for (std::size_t i = 1; i + 1 < fv.size(); ++i) {
      const Vec3 b = s.vertices[fv[i]] - o, c = s.vertices[fv[i + 1]] - o;
      const double D = a.dot(b.cross(c));
      const Vec3 sum = a + b + c;
      vol6 += D;
      first += D * sum;
      second += D * (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
    }
  }
  MassProperties p;
  p.volume = vol6 / 6.0;
  const Vec3 c = first / (4.0 * vol6);
  p.centroid = c + o;
  const Mat3 C = second / 120.0 - p.volume * c * c.transpose();
  p.inertia = C.trace() * Mat3::Identity() - C;
  compute_principal_frame(p);
  return p;
}

}  // namespace polydem
