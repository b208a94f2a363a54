#pragma once
// Embree side of the broadphase (private: keeps <embree3/rtcore.h> out of the
// public headers). One user geometry whose primitive i is body i, bounded by
// the caller's float box i; pairs come from rtcCollide of the scene with itself.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <tbb/enumerable_thread_specific.h>

#include "polydem/contact/aabb.hpp"
#include "polydem/contact/pair_list.hpp"

struct RTCDeviceTy;
struct RTCSceneTy;
struct RTCGeometryTy;

namespace polydem {

class EmbreeBvh {
 public:
  /// Creates the Embree device. Throws std::runtime_error with Embree's
  /// message when that fails.
  explicit EmbreeBvh(const std::string& config);
  ~EmbreeBvh();
  EmbreeBvh(const EmbreeBvh&) = delete;
  EmbreeBvh& operator=(const EmbreeBvh&) = delete;

  /// Builds a new BVH over `boxes`. The boxes are read again by refit() and
  /// find_pairs(), so they must stay alive and in place until the next build.
  void build(std::span<const FloatBox> boxes);
  /// Refits the BVH to the current contents of the boxes given to build().
  void refit();
  /// Replaces `out` by every pair i < j whose boxes overlap, sorted.
  void find_pairs(std::vector<BodyPair>& out);

 private:
  void check(const char* what);
  void release_scene();
  friend struct EmbreeCallbacks;

  RTCDeviceTy* device_ = nullptr;
  RTCSceneTy* scene_ = nullptr;
  RTCGeometryTy* geometry_ = nullptr;
  std::span<const FloatBox> boxes_;
  std::string first_error_;
  std::uint64_t query_ = 0;  // unique id of the running find_pairs()
  tbb::enumerable_thread_specific<std::vector<std::uint64_t>> keys_;
  std::vector<std::span<const std::uint64_t>> chunks_;
  PairSorter sorter_;
};

}  // namespace polydem
