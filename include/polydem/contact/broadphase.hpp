#pragma once
// Contact broadphase: from the tight world-frame bounds of N bodies, a list of
// body pairs that may be in contact, kept valid across steps as a Verlet list.
//
// Each body's tight box is inflated by `skin` on every side and rounded
// outward to float ("inflated box"). The pair list is every pair i < j whose
// inflated boxes overlap (closed intervals), sorted. An update() leaves boxes
// and pairs untouched while every body's tight box still lies inside its
// inflated box; otherwise it recomputes all inflated boxes and the pairs. So
// after every update() the list contains every pair whose tight boxes overlap
// (the Verlet property), and it stays so as long as bodies move less than
// `skin` along every axis (in particular less than skin/2) from where their
// boxes were last refreshed.
//
// Walls and the shear box are not bodies here; test them separately.
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "polydem/contact/aabb.hpp"
#include "polydem/contact/body_bounds.hpp"
#include "polydem/contact/pair_list.hpp"

namespace polydem {

enum class BroadphaseMethod {
  embree_bvh,      ///< Embree BVH, one user primitive per body, rtcCollide self-query
  sort_and_sweep,  ///< sort on lower x and sweep
  brute_force,     ///< all pairs, O(N^2): reference
};

/// What an update() did.
enum class BroadphaseAction {
  skipped,  ///< every body still inside its inflated box: nothing changed
  refit,    ///< boxes refreshed, BVH refitted in place, pairs recomputed
  rebuilt,  ///< boxes refreshed, BVH built anew, pairs recomputed
};

struct BroadphaseSettings {
  BroadphaseMethod method = BroadphaseMethod::embree_bvh;
  /// Inflation of every tight box on every side [m], >= 0.
  double skin = 0.0;
  /// Rebuild instead of refit once this many refits followed the last rebuild.
  int max_refits = 100;
  /// Rebuild instead of refit once the mean distance (max norm) the box
  /// centres moved since the last rebuild exceeds this multiple of the mean
  /// inflated-box half-width: a refitted tree loosens as bodies drift apart
  /// from the neighbours they were built with.
  double rebuild_drift = 0.5;
  /// Embree device configuration string ("" for defaults, e.g. "threads=1").
  std::string embree_config;
};

struct BroadphaseStats {
  std::uint64_t updates = 0;
  std::uint64_t skips = 0;
  std::uint64_t refits = 0;
  std::uint64_t rebuilds = 0;
};

class Broadphase {
 public:
  /// Throws std::invalid_argument for a negative skin and std::runtime_error
  /// when the Embree device cannot be created (with Embree's message).
  explicit Broadphase(BroadphaseSettings settings = {});
  ~Broadphase();
  Broadphase(Broadphase&&) noexcept;
  Broadphase& operator=(Broadphase&&) noexcept;

  /// One step: see the file comment. A change in body count, or invalidate(),
  /// forces a rebuild. Throws std::invalid_argument for a non-finite bound or
  /// one beyond max_broadphase_coordinate, std::runtime_error on an Embree
  /// error. Steady-state calls reuse their buffers; Embree's own commit may
  /// allocate.
  BroadphaseAction update(const BodyBounds& bounds);

  /// Makes the next update() rebuild (e.g. after bodies were teleported or
  /// swapped between indices).
  void invalidate();

  /// Candidate pairs after the last update(): first < second, sorted, unique.
  std::span<const BodyPair> pairs() const;
  /// Inflated box of every body after the last update() [m, world frame].
  std::span<const FloatBox> inflated_boxes() const;
  /// Bodies whose tight box had left its inflated box at the last update().
  std::size_t escaped_bodies() const;
  const BroadphaseStats& stats() const;
  const BroadphaseSettings& settings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace polydem
