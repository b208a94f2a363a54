#pragma once
// Sort-and-sweep pair finder on the x axis: sort boxes by lower x, then sweep
// each box against the following ones while their lower x is <= its upper x.
// Simple and fast for near-monodisperse sets; a body much larger than the
// rest sweeps over many small ones, so wide size ranges cost more.
#include <cstdint>
#include <span>
#include <vector>

#include "polydem/contact/aabb.hpp"
#include "polydem/contact/pair_list.hpp"

namespace polydem {

class SortAndSweep {
 public:
  /// Replaces `out` by every pair i < j with overlaps(boxes[i], boxes[j]), in
  /// lexicographic order: the same list as brute_force_pairs(). The order of
  /// the previous call is the starting guess for this call's sort (insertion
  /// sort, falling back to std::sort when the order changed a lot).
  void find_pairs(std::span<const FloatBox> boxes, std::vector<BodyPair>& out);

 private:
  std::vector<std::uint32_t> order_;  // body indices by increasing lower x
  std::vector<float> lower_x_;        // keys of order_, for the sort
  std::vector<FloatBox> sorted_;      // boxes in sweep order
  std::vector<std::uint64_t> keys_;
  PairSorter sorter_;
};

}  // namespace polydem
