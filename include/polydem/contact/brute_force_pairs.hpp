#pragma once
// Reference pair finder: tests every pair. O(N^2); for tests and benchmarks.
#include <span>
#include <vector>

#include "polydem/contact/aabb.hpp"
#include "polydem/contact/pair_list.hpp"

namespace polydem {

/// Replaces `out` by every pair i < j with overlaps(boxes[i], boxes[j]), in
/// lexicographic order.
void brute_force_pairs(std::span<const FloatBox> boxes, std::vector<BodyPair>& out);

}  // namespace polydem
