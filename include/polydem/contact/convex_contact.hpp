#pragma once
// Contact between two convex polyhedra: distance when apart, penetration when
// overlapping, in world coordinates. This is the per-pair entry point of the
// narrowphase: GJK (warm-started from the pair's ContactCache), then EPA when
// the pair overlaps, with a fast path for persistent contacts.
//
// Persistent contacts: when the cache holds the feature pair (face-vertex or
// edge-edge of A - B) of the last penetration, collide() re-evaluates it at the
// new poses and accepts it only with a certificate: the support function of
// A - B in the feature normal gives an upper bound on the depth, and a pyramid
// of Minkowski points (the facet polygon and the far support point) inside
// A - B gives a lower bound; if they agree to the tolerance the answer is as
// exact as EPA's, otherwise GJK + EPA run and refill the cache.
#include <cstdint>
#include <limits>

#include "polydem/contact/contact_cache.hpp"
#include "polydem/contact/contact_workspace.hpp"
#include "polydem/contact/epa.hpp"
#include "polydem/contact/gjk.hpp"
#include "polydem/contact/support.hpp"

namespace polydem {

enum class ContactStatus : std::uint8_t {
  separated,            ///< apart: distance > 0 is the gap
  beyond_max_distance,  ///< proved farther apart than max_distance (distance is a lower bound)
  touching,             ///< |distance| within the tolerance
  penetrating,          ///< distance < 0: minus the penetration depth
  failed,               ///< GJK/EPA did not converge; fields hold the best estimate
};

struct NarrowphaseSettings {
  /// Distances and depths are exact to relative_tolerance * (r_A + r_B).
  double relative_tolerance = 1e-12;
  int gjk_max_iterations = 64;
  int epa_max_iterations = 96;
  /// Early out for near pairs [m]: farther apart than this is only reported.
  double max_distance = std::numeric_limits<double>::infinity();
  /// Use (and fill) the cached feature pair for persistent contacts.
  bool feature_cache = true;
};

struct ConvexContact {
  ContactStatus status = ContactStatus::failed;
  /// Signed distance [m]: the gap when apart, minus the penetration depth
  /// (distance from the origin to the boundary of A - B) when overlapping.
  double distance = 0.0;
  Vec3 normal = Vec3::UnitX();   ///< unit, world, from A towards B
  Vec3 point_a = Vec3::Zero();   ///< witness on A's boundary (world)
  Vec3 point_b = Vec3::Zero();   ///< witness on B's boundary (world); point_b - point_a = distance * normal
  bool from_cache = false;       ///< answered by the certified cached feature
  std::uint8_t gjk_iterations = 0, epa_iterations = 0;
};

/// Contact of shape A at pose_a with shape B at pose_b. `cache` is the pair's
/// memory (reset it when the pair is new; a cache recorded for shapes with
/// other vertex or face counts is detected and reset here); `ws` is the
/// thread's scratch memory (only ws.epa is used). No heap allocation.
ConvexContact collide(const ConvexShape& a, const Pose& pose_a, const ConvexShape& b, const Pose& pose_b,
                      ContactCache& cache, ContactWorkspace& ws, const NarrowphaseSettings& settings = {});

/// The penetration of the feature pair that `cache` holds (a face of one body
/// against the other's vertex, or two edges; see ContactCache) at these
/// poses, without the certificate of collide(): the face's vertex follows
/// the support (hill climbing from the cached one, stored back in `cache`),
/// an edge pair must still support both bodies, and the depth along that
/// facet's normal, the normal and the witness points are collide()'s while
/// the same facet stays certified. Its depth is a smooth function of the
/// poses while the vertex stays the same, with the normal at the witness
/// points as its gradient for a motion of B. For a held single-point
/// contact (persistent_manifold.hpp). False (out untouched) when the cache
/// holds no overlapping feature for these shapes, the edges are parallel or
/// no longer supporting.
bool feature_contact(const ConvexShape& a, const Pose& pose_a, const ConvexShape& b, const Pose& pose_b,
                     ContactCache& cache, ConvexContact& out, const NarrowphaseSettings& settings = {});

/// Same without a cache (cold start each time).
ConvexContact collide(const ConvexShape& a, const Pose& pose_a, const ConvexShape& b, const Pose& pose_b,
                      ContactWorkspace& ws, const NarrowphaseSettings& settings = {});

}  // namespace polydem
