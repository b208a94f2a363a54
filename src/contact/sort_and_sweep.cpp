// Sort-and-sweep on the x axis with the previous step's order as the guess.
#include "polydem/contact/sort_and_sweep.hpp"

#include <algorithm>
#include <numeric>

namespace polydem {

namespace {

// Insertion sort of `order` by key[order[.]], giving up after `budget` moves.
// Returns false when it gave up (order is then a permutation, unsorted).
bool insertion_sort(std::vector<std::uint32_t>& order, std::vector<float>& keys, std::size_t budget) {
  std::size_t moves = 0;
  for (std::size_t i = 1; i < order.size(); ++i) {
    const float k = keys[i];
    const std::uint32_t v = order[i];
    std::size_t j = i;
    for (; j > 0 && keys[j - 1] > k; --j) {
      keys[j] = keys[j - 1];
      order[j] = order[j - 1];
      if (++moves > budget) {
        keys[j - 1] = k;  // fill the hole: (order, keys) stay a permutation
        order[j - 1] = v;
        return false;
      }
    }
    keys[j] = k;
    order[j] = v;
  }
  return true;
}

}  // namespace

void SortAndSweep::find_pairs(std::span<const FloatBox> boxes, std::vector<BodyPair>& out) {
  const std::size_t n = boxes.size();
  if (order_.size() != n) {
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), 0u);
  }
  lower_x_.resize(n);
  for (std::size_t i = 0; i < n; ++i) lower_x_[i] = boxes[order_[i]].lower[0];
  if (!insertion_sort(order_, lower_x_, 8 * n + 64)) {
    std::sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) {
      return boxes[a].lower[0] < boxes[b].lower[0] || (boxes[a].lower[0] == boxes[b].lower[0] && a < b);
    });
  }

  sorted_.resize(n);
  for (std::size_t i = 0; i < n; ++i) sorted_[i] = boxes[order_[i]];

  keys_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const FloatBox& a = sorted_[i];
    for (std::size_t j = i + 1; j < n && sorted_[j].lower[0] <= a.upper[0]; ++j) {
      const FloatBox& b = sorted_[j];
      // x overlap holds: b.lower.x >= a.lower.x by the sort, <= a.upper.x by the loop.
      if (a.lower[1] <= b.upper[1] && b.lower[1] <= a.upper[1] && a.lower[2] <= b.upper[2] &&
          b.lower[2] <= a.upper[2])
        keys_.push_back(pair_key(order_[i], order_[j]));
    }
  }
  const std::span<const std::uint64_t> chunk(keys_);
  sorter_.sort(n, std::span(&chunk, 1), out);
}

}  // namespace polydem
