#pragma once
// The broadphase's output: candidate body pairs in one canonical order
// (first < second, lexicographically sorted, no duplicates), so that results
// do not depend on thread count or on the order pairs were discovered in.
#include <compare>
#include <cstdint>
#include <span>
#include <vector>

namespace polydem {

struct BodyPair {
  std::uint32_t first = 0;   ///< smaller body index
  std::uint32_t second = 0;  ///< larger body index
  friend auto operator<=>(const BodyPair&, const BodyPair&) = default;
};

/// Packs an unordered pair of distinct bodies into one key, smaller index in
/// the high word, so that key order is pair order.
inline std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) {
  const std::uint64_t lo = a < b ? a : b;
  const std::uint64_t hi = a < b ? b : a;
  return (lo << 32) | hi;
}

/// Builds the canonical pair list from pair keys spread over several buffers
/// (one per thread, say). O(keys + bodies): a counting sort on the first body,
/// then a small sort of each body's partners. Scratch is reused between calls,
/// so steady-state calls do not allocate.
class PairSorter {
 public:
  /// Replaces `out` by the sorted, duplicate-free pairs of all keys in
  /// `chunks`. Every index in the keys must be < body_count.
  void sort(std::size_t body_count, std::span<const std::span<const std::uint64_t>> chunks,
            std::vector<BodyPair>& out);

 private:
  std::vector<std::uint32_t> offsets_;
};

}  // namespace polydem
