#pragma once
// A growable array in fixed-size blocks: growing allocates one more block and never moves or
// copies what is stored, so it holds at most one block more than its elements. (A
// std::vector that doubles holds up to twice its elements, and three times while it copies
// into the larger buffer: a bucket's A-buffer of 124 MB of fragments peaked at ~250 MB.)
// Elements are addressed by index; references stay valid until clear().
#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

namespace reyes {

template <class T, int kShift = 15>
class BlockVector {
 public:
  static constexpr size_t kBlock = size_t(1) << kShift;

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  size_t capacity() const { return blocks_.size() * kBlock; }
  T& operator[](size_t i) { return blocks_[i >> kShift][i & (kBlock - 1)]; }
  const T& operator[](size_t i) const { return blocks_[i >> kShift][i & (kBlock - 1)]; }

  // Allocates the blocks for n elements ahead (none are made).
  void reserve(size_t n) {
    while (capacity() < n) blocks_.push_back(std::make_unique<T[]>(kBlock));
  }
  template <class... Args>
  T& emplace_back(Args&&... args) {
    reserve(size_ + 1);
    T& slot = (*this)[size_++];
    slot = T{std::forward<Args>(args)...};
    return slot;
  }
  void push_back(const T& v) { emplace_back(v); }
  void clear() {
    blocks_.clear();
    size_ = 0;
  }

 private:
  std::vector<std::unique_ptr<T[]>> blocks_;
  size_t size_ = 0;
};

}  // namespace reyes
