// All-pairs reference: the independent truth for the other pair finders.
#include "polydem/contact/brute_force_pairs.hpp"

namespace polydem {

void brute_force_pairs(std::span<const FloatBox> boxes, std::vector<BodyPair>& out) {
  out.clear();
  const std::size_t n = boxes.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (overlaps(boxes[i], boxes[j]))
        out.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
}

}  // namespace polydem
