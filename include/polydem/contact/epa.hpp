#pragma once
// Expanding Polytope Algorithm: penetration depth of two overlapping convex
// polyhedra, in A's body frame, from the simplex GJK ended with.
//
// Promise on success: the depth is the distance from the origin to the
// boundary of A - B to within relative_tolerance * (r_A + r_B) (the loop stops
// only when an inner polytope face and the support plane in its normal agree
// to that bound), and the normal is the outward normal of that face. All
// storage is in the caller's EpaWorkspace: no heap allocation per call.
#include <cstdint>

#include "polydem/contact/gjk.hpp"

namespace polydem {

enum class EpaStatus : std::uint8_t {
  converged,        ///< depth, normal and witnesses valid to the tolerance
  touching,         ///< origin on the boundary (depth within tolerance of 0)
  max_iterations,   ///< iteration limit: the result is the best face so far (depth is a lower bound)
  out_of_capacity,  ///< workspace full: as max_iterations
  degenerate,       ///< could not build a full-dimensional polytope around the origin
};

struct EpaSettings {
  double relative_tolerance = 1e-12;
  int max_iterations = 96;
};

/// Fixed-capacity scratch memory for EPA (about 30 kB). One per thread.
struct EpaWorkspace {
  static constexpr int kMaxVertices = 128;
  static constexpr int kMaxFaces = 2 * kMaxVertices;
  struct Face {
    Vec3 n;           ///< outward unit normal
    double d;         ///< n . v0: signed distance of the plane from the origin
    std::uint16_t v[3];
    std::uint16_t adj[3];     ///< neighbour across edge (v[i], v[i+1])
    std::uint8_t adj_edge[3]; ///< that edge's index in the neighbour
    std::uint8_t alive;
    std::uint32_t pass;
  };
  SupportPoint vertices[kMaxVertices];
  Face faces[kMaxFaces];
  std::uint16_t free_faces[kMaxFaces];
  int vertex_count = 0, face_count = 0, free_count = 0;
};

struct EpaResult {
  EpaStatus status = EpaStatus::degenerate;
  double depth = 0.0;            ///< [m], >= -tolerance
  Vec3 normal = Vec3::UnitX();   ///< unit, from A towards B (A frame): moving B by depth * normal separates
  Vec3 point_a = Vec3::Zero();   ///< deepest point of A inside B, on A's boundary (A frame)
  Vec3 point_b = Vec3::Zero();   ///< matching point on B's boundary: point_a - point_b = depth * normal
  int iterations = 0;
  /// The Minkowski vertices of the final face (for feature classification).
  SupportPoint face[3];
};

/// `simplex` is GJK's final simplex for an overlapping pair (any count 1..4).
EpaResult epa(const MinkowskiPair& pair, const GjkSimplex& simplex, EpaWorkspace& ws,
              const EpaSettings& settings = {});

}  // namespace polydem
