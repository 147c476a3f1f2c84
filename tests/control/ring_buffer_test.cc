#include "beamguide/control/ring_buffer.h"

#include <gtest/gtest.h>

#include <deque>

namespace beamguide::control {
namespace {

// Against std::deque as a reference: a window that slides, grows past its
// capacity while wrapped around, drains and is cleared keeps the same items
// in the same order.
TEST(RingBuffer, KeepsTheOrderOfADequeThroughWrapsAndGrowth) {
  RingBuffer<int> ring;
  std::deque<int> reference;
  int next = 0;
  auto check = [&] {
    ASSERT_EQ(ring.size(), reference.size());
    ASSERT_EQ(ring.empty(), reference.empty());
    for (std::size_t i = 0; i < reference.size(); ++i) ASSERT_EQ(ring[i], reference[i]) << "item " << i;
    if (!reference.empty()) {
      ASSERT_EQ(ring.front(), reference.front());
      ASSERT_EQ(ring.back(), reference.back());
    }
  };
  // a steady window of 10 sliding for a while (wraps the first 16 slots many times)
  for (int k = 0; k < 100; ++k) {
    ring.push_back(next);
    reference.push_back(next++);
    if (reference.size() > 10) {
      ring.pop_front();
      reference.pop_front();
    }
    check();
  }
  // grows to 70 from a wrapped state (three doublings), then drains
  for (int k = 0; k < 60; ++k) {
    ring.push_back(next);
    reference.push_back(next++);
    check();
  }
  while (!reference.empty()) {
    ring.pop_front();
    reference.pop_front();
    check();
  }
  ring.push_back(1);
  ring.clear();
  EXPECT_TRUE(ring.empty());
  ring.push_back(7);
  EXPECT_EQ(ring.front(), 7);
  EXPECT_EQ(ring.size(), 1u);
}

}  // namespace
}  // namespace beamguide::control
