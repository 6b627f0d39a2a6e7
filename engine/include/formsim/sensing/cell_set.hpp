#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace formsim {

// A set of 64-bit grid-cell keys: open addressing, linear probing, kept at
// most half full. ObstacleMemory asks it at every ray hit whether the hit's
// cell holds a sensed point already: one probe or two, where a sorted
// vector took a binary search and moved its tail on every insert.
class CellSet {
 public:
  explicit CellSet(std::size_t expected = 0) { rehash(capacity_for(expected)); }

  // Adds `key`; false when it was there already.
  bool insert(std::int64_t key) {
    std::size_t i = slot(key);
    for (; used_[i]; i = (i + 1) & mask_)
      if (keys_[i] == key) return false;
    if (2 * (count_ + 1) > keys_.size()) {
      rehash(2 * keys_.size());
      i = slot(key);
      while (used_[i]) i = (i + 1) & mask_;
    }
    keys_[i] = key;
    used_[i] = 1;
    ++count_;
    return true;
  }
  bool contains(std::int64_t key) const {
    for (std::size_t i = slot(key); used_[i]; i = (i + 1) & mask_)
      if (keys_[i] == key) return true;
    return false;
  }
  std::size_t size() const { return count_; }

 private:
  static std::size_t capacity_for(std::size_t n) {
    std::size_t c = 16;
    while (c < 2 * n) c *= 2;
    return c;
  }
  // Fibonacci hashing: grid keys differ in their low bits of x and of y.
  std::size_t slot(std::int64_t key) const {
    return static_cast<std::size_t>((static_cast<std::uint64_t>(key) * 0x9e3779b97f4a7c15ULL) >>
                                    shift_);
  }
  void rehash(std::size_t capacity) {
    std::vector<std::int64_t> keys(capacity);
    std::vector<char> used(capacity, 0);
    keys.swap(keys_);
    used.swap(used_);
    mask_ = capacity - 1;
    shift_ = 64;
    for (std::size_t c = capacity; c > 1; c /= 2) --shift_;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      if (!used[k]) continue;
      std::size_t i = slot(keys[k]);
      while (used_[i]) i = (i + 1) & mask_;
      keys_[i] = keys[k];
      used_[i] = 1;
    }
  }

  std::vector<std::int64_t> keys_;
  std::vector<char> used_;
  std::size_t count_ = 0;
  std::size_t mask_ = 0;
  int shift_ = 64;
};

}  // namespace formsim
