#pragma once
// Stable sort by a 64-bit key in linear time (least significant digit first),
// for the million-element arrays of large meshes, where std::sort was a tenth
// of detection. Digits that every key shares are skipped, so short keys cost
// fewer passes. Arrays of a few thousand already sort faster so (welding the
// scan's 8.8k vertices: its topology 2.2 -> 1.8 ms); smaller ones go to
// std::stable_sort (the same order: both are stable).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "facerig/huge_pages.hpp"

namespace facerig {

// Sorts `items` by key(item) (a uint64_t), keeping the order of equal keys.
template <class T, class Key>
void radix_sort(std::vector<T>& items, Key key) {
  const size_t n = items.size();
  if (n < (size_t(1) << 12)) {
    std::stable_sort(items.begin(), items.end(), [&](const T& a, const T& b) { return key(a) < key(b); });
    return;
  }
  // 11-bit digits: 2048 buckets keep the scatter's write streams in cache.
  constexpr int kBits = 11;
  constexpr uint64_t kMask = (uint64_t(1) << kBits) - 1;
  uint64_t any = 0, all = ~uint64_t(0);
  for (const T& x : items) {
    any |= key(x);
    all &= key(x);
  }
  std::vector<T> buffer;
  std::vector<size_t> start(kMask + 2);
  for (int shift = 0; shift < 64; shift += kBits) {
    if ((((any ^ all) >> shift) & kMask) == 0) continue;  // one digit for all
    if (buffer.empty()) assign_on_huge_pages(buffer, n, T{});
    std::fill(start.begin(), start.end(), 0);
    for (const T& x : items) ++start[((key(x) >> shift) & kMask) + 1];
    for (size_t d = 0; d + 1 < start.size(); ++d) start[d + 1] += start[d];
    for (const T& x : items) buffer[start[(key(x) >> shift) & kMask]++] = x;
    items.swap(buffer);
  }
}

}  // namespace facerig
