#pragma once
// The one scan over a shape's faces (internal to src/contact): the face that
// maximises a score of its plane. Ties go to the lowest index.
#include <cmath>
#include <cstdint>

#include "polydem/geometry/convex_shape.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace polydem::detail {

struct FaceExtreme {
  std::uint32_t face = 0;
  double value = -INFINITY;  ///< the maximal score (-inf for a shape without faces)
};

/// Face maximising score(plane) over the shape's face planes.
template <class Score>
FaceExtreme argmax_face(const ConvexShape& s, Score&& score) {
  FaceExtreme best;
  for (std::uint32_t f = 0; f < s.face_count(); ++f) {
    const double v = score(s.face_planes[f]);
    if (v > best.value) best.value = v, best.face = f;
  }
  return best;
}

/// Face whose outward normal is most aligned with `direction` (body frame,
/// need not be unit); value = normal . direction. With the shape's normals as
/// structure of arrays the scan runs two faces at a time (SSE2): the maximum
/// first, then the first face that reaches it. The scores are formed as
/// Eigen's dot forms them, (x x' + y y') + z z', and NaN scores are skipped
/// as the scalar scan skips them, so the answer is the scalar scan's.
inline FaceExtreme most_aligned_face(const ConvexShape& s, const Vec3& direction) {
  const std::size_t nf = s.face_count();
#if defined(__SSE2__)
  if (s.normal_soa.size() == 3 * nf && nf >= 2) {
    const double* nx = s.normal_soa.data();
    const double* ny = nx + nf;
    const double* nz = ny + nf;
    const double dx = direction.x(), dy = direction.y(), dz = direction.z();
    const __m128d vx = _mm_set1_pd(dx), vy = _mm_set1_pd(dy), vz = _mm_set1_pd(dz);
    __m128d best = _mm_set1_pd(-INFINITY);
    std::size_t f = 0;
    for (; f + 2 <= nf; f += 2) {
      const __m128d v = _mm_add_pd(_mm_add_pd(_mm_mul_pd(_mm_loadu_pd(nx + f), vx), _mm_mul_pd(_mm_loadu_pd(ny + f), vy)),
                                   _mm_mul_pd(_mm_loadu_pd(nz + f), vz));
      best = _mm_max_pd(v, best);  // a NaN in v keeps best
    }
    double lanes[2];
    _mm_storeu_pd(lanes, best);
    double m = lanes[0] > lanes[1] ? lanes[0] : lanes[1];
    for (; f < nf; ++f) {
      const double v = (nx[f] * dx + ny[f] * dy) + nz[f] * dz;
      if (v > m) m = v;
    }
    FaceExtreme e;
    if (!(m > -INFINITY)) return e;  // every score NaN or -inf: the scalar scan's answer
    for (std::uint32_t g = 0; g < nf; ++g) {
      const double v = (nx[g] * dx + ny[g] * dy) + nz[g] * dz;
      if (v == m) return {g, v};  // v, not m: +0 and -0 compare equal
    }
    return e;
  }
#endif
  return argmax_face(s, [&](const Plane& p) { return p.normal.dot(direction); });
}

/// Face plane with the largest signed distance to `point` (body frame): value
/// <= 0 exactly when the point is inside the shape, and then -value is the
/// distance to the boundary.
inline FaceExtreme farthest_face_plane(const ConvexShape& s, const Vec3& point) {
  return argmax_face(s, [&](const Plane& p) { return p.signed_distance(point); });
}

}  // namespace polydem::detail
