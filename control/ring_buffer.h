// A first-in first-out window on one growing array (a power-of-two capacity,
// indices folded by a mask): push_back and pop_front without the per-element
// bookkeeping of std::deque, for the per-tick sliding windows of the control
// loop. It grows (doubling) when full and never shrinks, so a window of a
// steady size allocates only while it first fills.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace beamguide::control {

template <typename T>
class RingBuffer {
 public:
  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  // element i from the oldest (0) to the newest (size() - 1)
  const T& operator[](std::size_t i) const { return items_[(head_ + i) & mask_]; }
  const T& front() const { return (*this)[0]; }
  const T& back() const { return (*this)[size_ - 1]; }

  void clear() {
    head_ = 0;
    size_ = 0;
  }
  void push_back(const T& item) {
    if (size_ == items_.size()) Grow();
    items_[(head_ + size_) & mask_] = item;
    ++size_;
  }
  void pop_front() {
    head_ = (head_ + 1) & mask_;
    --size_;
  }

 private:
  void Grow() {
    std::vector<T> bigger(items_.empty() ? 16 : 2 * items_.size());
    for (std::size_t i = 0; i < size_; ++i) bigger[i] = (*this)[i];
    items_ = std::move(bigger);
    mask_ = items_.size() - 1;
    head_ = 0;
  }

  std::vector<T> items_;
  std::size_t mask_ = 0;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace beamguide::control
