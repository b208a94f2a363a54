#pragma once
// Shapes and random placements shared by the narrowphase tests.
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "polydem/contact/support.hpp"
#include "polydem/geometry/cut_particle.hpp"
#include "polydem/util/random.hpp"
#include "../sanitized.hpp"

namespace polydem::testing {

using ::kSanitized;

inline ConvexShape box_shape(const Vec3& half) {
  std::vector<Vec3> p;
  for (int i = 0; i < 8; ++i)
    p.emplace_back((i & 1 ? 1 : -1) * half.x(), (i & 2 ? 1 : -1) * half.y(), (i & 4 ? 1 : -1) * half.z());
  return ConvexShape::from_points(p);
}

inline ConvexShape random_hull(Random& rng, int n, double radius) {
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) {
    Vec3 v;
    do v = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    while (v.squaredNorm() > 1);
    p.push_back(radius * v);
  }
  return ConvexShape::from_points(p);
}

inline Mat3 random_rotation(Random& rng) {
  Eigen::Quaterniond q(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  if (q.norm() < 1e-3) q = Eigen::Quaterniond::Identity();
  return q.normalized().toRotationMatrix();
}

inline Vec3 random_unit(Random& rng) {
  const double z = rng.uniform(-1, 1), phi = rng.uniform(0, 2 * M_PI), s = std::sqrt(1 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}

/// Support value max_v d . (R v) of a shape under a rotation.
inline double extent(const ConvexShape& s, const Mat3& R, const Vec3& d) {
  double h = -INFINITY;
  for (const Vec3& v : s.vertices) h = std::max(h, d.dot(R * v));
  return h;
}

/// Places B along a random direction from A so that the overlap of their
/// extents along that direction is `overlap` [m] (negative: a gap).
inline void place(const ConvexShape& a, const ConvexShape& b, Random& rng, double overlap, Pose& pa, Pose& pb) {
  pa.rotation = random_rotation(rng);
  pa.position = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)) * 0.05;
  pb.rotation = random_rotation(rng);
  const Vec3 u = random_unit(rng);
  const double c = extent(a, pa.rotation, u) + extent(b, pb.rotation, -u) - overlap;
  pb.position = pa.position + c * u;
}

/// A library of cut-sphere particles of a few resolutions (built once).
struct Library {
  std::vector<CutParticle> coarse;  ///< icosphere level 1
  std::vector<CutParticle> fine;    ///< icosphere level 2
  std::vector<ConvexShape> hulls;   ///< hulls of random points
  static const Library& get() {
    static const Library lib = [] {
      Library l;
      for (int level : {1, 2}) {
        ParticleSpec spec;
        spec.sphere = {SphereTessellation::icosphere, level, SphereFit::inscribed};
        spec.curved_volume = false;
        const ParticleFactory f(spec);
        for (std::uint64_t s = 0; s < 12; ++s) (level == 1 ? l.coarse : l.fine).push_back(f.make(0.01, s + 17));
      }
      Random rng(99);
      for (int i = 0; i < 8; ++i) l.hulls.push_back(random_hull(rng, 12 + 6 * i, 0.01));
      return l;
    }();
    return lib;
  }
};

inline int env_count(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : fallback;
}


/// Pair count of an oracle test: the environment variable `name` if set,
/// else `release`, or `sanitized` in AddressSanitizer builds (an order of
/// magnitude slower; scripts/test runs them as a second pass).
inline int oracle_pairs(const char* name, int release, int sanitized) {
  return env_count(name, kSanitized ? sanitized : release);
}

}  // namespace polydem::testing
