// Verlet bookkeeping shared by all methods: decide skip / refit / rebuild,
// refresh the inflated boxes, and hand them to the chosen pair finder.
#include "polydem/contact/broadphase.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "broadphase_embree.hpp"
#include "polydem/contact/brute_force_pairs.hpp"
#include "polydem/contact/sort_and_sweep.hpp"

namespace polydem {

namespace {

void check_finite(const Vec3& lower, const Vec3& upper) {
  for (int k = 0; k < 3; ++k)
    if (!(std::abs(lower[k]) <= max_broadphase_coordinate && std::abs(upper[k]) <= max_broadphase_coordinate &&
          lower[k] <= upper[k]))
      throw std::invalid_argument("Broadphase::update: body bound not finite, out of range or lower > upper");
}

std::array<float, 3> centre(const FloatBox& b) {
  return {0.5f * (b.lower[0] + b.upper[0]), 0.5f * (b.lower[1] + b.upper[1]), 0.5f * (b.lower[2] + b.upper[2])};
}

}  // namespace

struct Broadphase::Impl {
  BroadphaseSettings settings;
  BroadphaseStats stats;
  std::vector<FloatBox> boxes;
  std::vector<std::array<float, 3>> build_centres;  // box centres at the last rebuild
  double build_half_width = 0.0;                    // mean half-width at the last rebuild
  std::vector<BodyPair> pairs;
  std::size_t escaped = 0;
  int refits_since_rebuild = 0;
  bool invalid = true;
  std::unique_ptr<EmbreeBvh> bvh;
  SortAndSweep sweep;

  void refresh_boxes(const BodyBounds& bounds) {
    Vec3 lo, hi;
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      bounds.get(i, lo, hi);
      check_finite(lo, hi);
      boxes[i] = inflate_to_float(lo, hi, settings.skin);
    }
  }

  std::size_t count_escaped(const BodyBounds& bounds) const {
    std::size_t n = 0;
    Vec3 lo, hi;
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      bounds.get(i, lo, hi);
      if (!contains(boxes[i], lo, hi)) ++n;
    }
    return n;
  }

  void remember_build() {
    build_centres.resize(boxes.size());
    double width = 0.0;
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      build_centres[i] = centre(boxes[i]);
      const FloatBox& b = boxes[i];
      width += std::max({b.upper[0] - b.lower[0], b.upper[1] - b.lower[1], b.upper[2] - b.lower[2]});
    }
    build_half_width = boxes.empty() ? 0.0 : 0.5 * width / static_cast<double>(boxes.size());
  }

  // Mean max-norm distance the box centres moved since the last rebuild.
  double mean_drift() const {
    double sum = 0.0;
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const auto c = centre(boxes[i]);
      const auto& c0 = build_centres[i];
      sum += std::max({std::abs(c[0] - c0[0]), std::abs(c[1] - c0[1]), std::abs(c[2] - c0[2])});
    }
    return boxes.empty() ? 0.0 : sum / static_cast<double>(boxes.size());
  }

  void find_pairs(bool rebuild) {
    switch (settings.method) {
      case BroadphaseMethod::embree_bvh:
        if (rebuild)
          bvh->build(boxes);
        else
          bvh->refit();
        bvh->find_pairs(pairs);
        break;
      case BroadphaseMethod::sort_and_sweep:
        sweep.find_pairs(boxes, pairs);
        break;
      case BroadphaseMethod::brute_force:
        brute_force_pairs(boxes, pairs);
        break;
    }
  }
};

Broadphase::Broadphase(BroadphaseSettings settings) : impl_(std::make_unique<Impl>()) {
  if (!(settings.skin >= 0.0) || !std::isfinite(settings.skin))
    throw std::invalid_argument("Broadphase: skin must be finite and >= 0");
  impl_->settings = std::move(settings);
  if (impl_->settings.method == BroadphaseMethod::embree_bvh)
    impl_->bvh = std::make_unique<EmbreeBvh>(impl_->settings.embree_config);
}

Broadphase::~Broadphase() = default;
Broadphase::Broadphase(Broadphase&&) noexcept = default;
Broadphase& Broadphase::operator=(Broadphase&&) noexcept = default;

BroadphaseAction Broadphase::update(const BodyBounds& bounds) {
  Impl& m = *impl_;
  ++m.stats.updates;
  const bool resized = bounds.size() != m.boxes.size();
  if (!resized && !m.invalid) {
    m.escaped = m.count_escaped(bounds);
    if (m.escaped == 0) {
      ++m.stats.skips;
      return BroadphaseAction::skipped;
    }
  } else {
    m.escaped = bounds.size();
  }

  bool rebuild = resized || m.invalid || m.refits_since_rebuild >= m.settings.max_refits;
  m.invalid = true;  // stays so if refreshing or the pair finder throws
  m.boxes.resize(bounds.size());
  m.refresh_boxes(bounds);
  rebuild = rebuild || m.mean_drift() > m.settings.rebuild_drift * m.build_half_width;
  m.find_pairs(rebuild);
  m.invalid = false;
  if (rebuild) {
    m.remember_build();
    m.refits_since_rebuild = 0;
    ++m.stats.rebuilds;
    return BroadphaseAction::rebuilt;
  }
  ++m.refits_since_rebuild;
  ++m.stats.refits;
  return BroadphaseAction::refit;
}

void Broadphase::invalidate() { impl_->invalid = true; }
std::span<const BodyPair> Broadphase::pairs() const { return impl_->pairs; }
std::span<const FloatBox> Broadphase::inflated_boxes() const { return impl_->boxes; }
std::size_t Broadphase::escaped_bodies() const { return impl_->escaped; }
const BroadphaseStats& Broadphase::stats() const { return impl_->stats; }
const BroadphaseSettings& Broadphase::settings() const { return impl_->settings; }

}  // namespace polydem
