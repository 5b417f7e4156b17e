// LatestSlot: the window gets the newest value once, never an older one after a newer, and the
// producer never waits for a consumer that does not take.
#include <humanpt/session/latest_slot.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

using humanpt::LatestSlot;

TEST(LatestSlot, GivesTheNewestOnceAndNothingBeforeThePublish) {
  LatestSlot<int> slot;
  EXPECT_EQ(slot.take(), nullptr);
  slot.publish(std::make_shared<const int>(1));
  slot.publish(std::make_shared<const int>(2));  // replaces the untaken 1
  const auto v = slot.take();
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(*v, 2);
  EXPECT_EQ(slot.take(), nullptr);  // taken: nothing new
  slot.publish(std::make_shared<const int>(3));
  EXPECT_EQ(*slot.take(), 3);
}

TEST(LatestSlot, ATakerInAnotherThreadSeesIncreasingValuesEndingWithTheLast) {
  LatestSlot<int> slot;
  constexpr int kLast = 20000;
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (int i = 1; i <= kLast; ++i) slot.publish(std::make_shared<const int>(i));
    done = true;
  });
  int last = 0, taken = 0;
  bool increasing = true;
  for (;;) {
    const bool finished = done.load();  // every publish happened before `done`: a null take after it is the end
    if (auto v = slot.take()) {
      increasing = increasing && *v > last;
      last = *v;
      ++taken;
    } else if (finished) {
      break;
    }
  }
  producer.join();
  EXPECT_TRUE(increasing);
  EXPECT_EQ(last, kLast);
  EXPECT_GE(taken, 1);
}
