#include "polydem/geometry/curved_body.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace polydem {
namespace {

using Vec2 = Eigen::Vector2d;

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Signed area of the disc of radius r (centre 0) intersected with triangle (0, a, b).
double disc_triangle_area(const Vec2& a, const Vec2& b, double r) {
  auto sector = [r](const Vec2& u, const Vec2& v) { return 0.5 * r * r * std::atan2(cross2(u, v), u.dot(v)); };
  const Vec2 d = b - a;
  const double A = d.squaredNorm();
  if (A == 0.0) return 0.0;
  const double B = a.dot(d), C = a.squaredNorm() - r * r;
  const double disc = B * B - A * C;
  if (disc <= 0.0) return sector(a, b);
  const double s = std::sqrt(disc);
  // Roots written to avoid cancellation.
  const double q = -(B + std::copysign(s, B));
  double t1 = q / A, t2 = (q != 0.0) ? C / q : 0.0;
  if (t1 > t2) std::swap(t1, t2);
  if (t2 <= 0.0 || t1 >= 1.0) return sector(a, b);
  const Vec2 p1 = t1 > 0.0 ? Vec2(a + t1 * d) : a;
  const Vec2 p2 = t2 < 1.0 ? Vec2(a + t2 * d) : b;
  return sector(a, p1) + 0.5 * cross2(p1, p2) + sector(p2, b);
}

/// Tanh-sinh (double-exponential) quadrature of f over [a, b]; copes with the
/// square-root endpoint behaviour of slice areas. Stops when two successive
/// step halvings agree to `rel_tol` of the running estimate.
template <class F>
double tanh_sinh(F&& f, double a, double b, double rel_tol = 1e-15) {
  const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
  if (half <= 0.0) return 0.0;
  const double pi2 = 0.5 * std::numbers::pi;
  auto term = [&](double t) {
    const double u = pi2 * std::sinh(t);
    const double cu = std::cosh(u);
    const double w = pi2 * std::cosh(t) / (cu * cu);
    // Distance of the node from each end, computed without cancellation.
    const double from_end = 1.0 / (std::exp(u) * cu);  // 1 - tanh(u)
    const double xp = b - half * from_end, xm = a + half * from_end;
    return w * (f(xp) + f(xm));
  };
  const double t_max = 3.2;
  double h = 0.5;
  double sum = pi2 * f(mid);
  for (double t = h; t <= t_max; t += h) sum += term(t);
  double estimate = sum * h;
  for (int level = 0; level < 8; ++level) {
    h *= 0.5;
    for (double t = h; t <= t_max; t += 2 * h) sum += term(t);
    const double next = sum * h;
    if (std::abs(next - estimate) <= rel_tol * std::abs(next) && level >= 2) return next * half;
    estimate = next;
  }
  return estimate * half;
}

}  // namespace

double spherical_cap_volume(double radius, double height) {
  return std::numbers::pi * height * height * (3.0 * radius - height) / 3.0;
}

double disc_halfplanes_area(double r, std::span<const Eigen::Vector3d> lines) {
  // Convex polygon: a square around the disc clipped by each half-plane.
  std::vector<Vec2> poly = {{-2 * r, -2 * r}, {2 * r, -2 * r}, {2 * r, 2 * r}, {-2 * r, 2 * r}};
  std::vector<Vec2> next;
  for (const Eigen::Vector3d& l : lines) {
    const Vec2 a(l.x(), l.y());
    const double b = l.z();
    next.clear();
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vec2& p = poly[i];
      const Vec2& q = poly[(i + 1) % poly.size()];
      const double sp = a.dot(p) - b, sq = a.dot(q) - b;
      if (sp <= 0.0) next.push_back(p);
      if ((sp < 0.0 && sq > 0.0) || (sp > 0.0 && sq < 0.0)) next.push_back(p + (sp / (sp - sq)) * (q - p));
    }
    poly.swap(next);
    if (poly.size() < 3) return 0.0;
  }
  double area = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) area += disc_triangle_area(poly[i], poly[(i + 1) % poly.size()], r);
  return area;
}

double curved_body_volume(double R, std::span<const Plane> planes) {
  if (!(R > 0)) throw std::invalid_argument("curved body: radius must be positive");
  for (const Plane& p : planes)
    if (!(p.offset >= 0.0) || std::abs(p.normal.norm() - 1.0) > 1e-12)
      throw std::invalid_argument("curved body: planes need unit normals and non-negative offsets");
  // Planes beyond the ball do not cut it.
  std::vector<Plane> cuts;
  for (const Plane& p : planes)
    if (p.offset < R) cuts.push_back(p);
  if (cuts.empty()) return 4.0 / 3.0 * std::numbers::pi * R * R * R;

  // Slice axis: the candidate direction farthest from every plane normal, so
  // that no slice line degenerates.
  const std::array<Vec3, 7> candidates = {Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 1).normalized(),
                                          Vec3(1, -1, 1).normalized(), Vec3(-1, 1, 1).normalized(),
                                          Vec3(1, 1, -1).normalized()};
  Vec3 axis = candidates[0];
  double best = -1.0;
  for (const Vec3& c : candidates) {
    double worst = INFINITY;
    for (const Plane& p : cuts) worst = std::min(worst, 1.0 - std::abs(p.normal.dot(c)));
    if (worst > best) best = worst, axis = c;
  }
  const Mat3 frame = Eigen::Quaterniond::FromTwoVectors(axis, Vec3::UnitZ()).toRotationMatrix();
  std::vector<Plane> local;
  for (const Plane& p : cuts) local.push_back({frame * p.normal, p.offset});

  // Heights where the slice topology changes.
  std::vector<double> breaks = {-R, R};
  auto add_sphere_line_hits = [&](const Vec3& p0, const Vec3& u) {
    const double A = u.squaredNorm(), B = p0.dot(u), C = p0.squaredNorm() - R * R;
    const double disc = B * B - A * C;
    if (A > 0 && disc >= 0) {
      const double s = std::sqrt(disc);
      breaks.push_back(p0.z() + u.z() * (-B - s) / A);
      breaks.push_back(p0.z() + u.z() * (-B + s) / A);
    }
  };
  const std::size_t n = local.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& ni = local[i].normal;
    const double d = local[i].offset;
    const double s = std::sqrt(std::max(0.0, (1 - ni.z() * ni.z()) * (R * R - d * d)));
    breaks.push_back(d * ni.z() - s);
    breaks.push_back(d * ni.z() + s);
    breaks.push_back(d * ni.z());  // height of the cut circle's centre
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec3& nj = local[j].normal;
      const Vec3 u = ni.cross(nj);
      if (u.squaredNorm() < 1e-28) continue;
      // Point on both planes closest to the origin.
      const Vec3 p0 = (local[i].offset * nj.cross(u) + local[j].offset * u.cross(ni)) / u.squaredNorm();
      add_sphere_line_hits(p0, u);
      if (std::abs(u.z()) < 1e-12 * u.norm()) breaks.push_back(p0.z());
      for (std::size_t k = j + 1; k < n; ++k) {
        const Vec3& nk = local[k].normal;
        const double det = ni.dot(nj.cross(nk));
        if (std::abs(det) < 1e-14) continue;
        const Vec3 x = (local[i].offset * nj.cross(nk) + local[j].offset * nk.cross(ni) + local[k].offset * ni.cross(nj)) / det;
        if (x.squaredNorm() < R * R) breaks.push_back(x.z());
      }
    }
  }
  for (double& b : breaks) b = std::clamp(b, -R, R);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end(), [R](double a, double b) { return b - a <= 1e-15 * R; }),
               breaks.end());

  std::vector<Eigen::Vector3d> lines(n);
  auto slice_area = [&](double z) {
    const double r2 = R * R - z * z;
    if (r2 <= 0.0) return 0.0;
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& ni = local[i].normal;
      const double b = local[i].offset - ni.z() * z;
      if (ni.x() == 0.0 && ni.y() == 0.0) {
        if (b < 0.0) return 0.0;
        continue;
      }
      lines[m++] = Eigen::Vector3d(ni.x(), ni.y(), b);
    }
    return disc_halfplanes_area(std::sqrt(r2), std::span<const Eigen::Vector3d>(lines.data(), m));
  };
  double volume = 0.0;
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) volume += tanh_sinh(slice_area, breaks[i], breaks[i + 1]);
  return volume;
}

}  // namespace polydem
