// Canonical pair list from per-thread key buffers: counting sort on the first
// body, then each body's partners sorted and deduplicated.
#include <algorithm>

#include "polydem/contact/pair_list.hpp"

namespace polydem {

namespace {

// Partner lists are short (a handful per body) except around a few large
// bodies; insertion sort handles the common case without call overhead.
void sort_partners(BodyPair* begin, BodyPair* end) {
  if (end - begin > 24) {
    std::sort(begin, end, [](const BodyPair& a, const BodyPair& b) { return a.second < b.second; });
    return;
  }
  for (BodyPair* i = begin + 1; i < end; ++i) {
    const BodyPair v = *i;
    BodyPair* j = i;
    for (; j > begin && (j - 1)->second > v.second; --j) *j = *(j - 1);
    *j = v;
  }
}

}  // namespace

void PairSorter::sort(std::size_t body_count, std::span<const std::span<const std::uint64_t>> chunks,
                      std::vector<BodyPair>& out) {
  offsets_.assign(body_count + 1, 0);
  std::size_t total = 0;
  for (const auto chunk : chunks) {
    total += chunk.size();
    for (const std::uint64_t key : chunk) ++offsets_[(key >> 32) + 1];
  }
  for (std::size_t i = 0; i < body_count; ++i) offsets_[i + 1] += offsets_[i];

  out.resize(total);
  // offsets_[i] now is the start of body i's bucket; advance it while filling,
  // after which offsets_[i] is the end of bucket i = start of bucket i + 1.
  for (const auto chunk : chunks)
    for (const std::uint64_t key : chunk) {
      const auto first = static_cast<std::uint32_t>(key >> 32);
      out[offsets_[first]++] = {first, static_cast<std::uint32_t>(key)};
    }

  std::size_t write = 0;
  std::size_t begin = 0;
  for (std::size_t i = 0; i < body_count; ++i) {
    const std::size_t end = offsets_[i];
    sort_partners(out.data() + begin, out.data() + end);
    for (std::size_t k = begin; k < end; ++k)
      if (k == begin || out[k].second != out[k - 1].second) out[write++] = out[k];
    begin = end;
  }
  out.resize(write);
}

}  // namespace polydem
