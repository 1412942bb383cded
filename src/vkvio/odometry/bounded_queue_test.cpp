// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/odometry/bounded_queue.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "vkvio/odometry/backend_inbox.hpp"

namespace vkvio::odometry {
namespace {

TEST(BoundedQueue, IsFifoAndDrainsAfterClose) {
  BoundedQueue<int> q(4);
  EXPECT_TRUE(q.push(1));
  EXPECT_TRUE(q.push(2));
  q.close();
  EXPECT_FALSE(q.push(3));
  EXPECT_EQ(q.pop(), 1);
  EXPECT_EQ(q.pop(), 2);
  EXPECT_EQ(q.pop(), std::nullopt);
  EXPECT_EQ(q.try_pop(), std::nullopt);
}

TEST(BoundedQueue, PushWaitsWhileFull) {
  BoundedQueue<int> q(2);
  q.push(1);
  q.push(2);
  std::atomic<bool> pushed{false};
  std::thread producer([&] {
    q.push(3);
    pushed = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(pushed.load());
  EXPECT_EQ(q.pop(), 1);
  producer.join();
  EXPECT_TRUE(pushed.load());
  EXPECT_EQ(q.size(), 2u);
}

TEST(BoundedQueue, CloseWakesAWaitingConsumer) {
  BoundedQueue<int> q(2);
  std::thread consumer([&] { EXPECT_EQ(q.pop(), std::nullopt); });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  q.close();
  consumer.join();
}

TEST(BoundedQueue, DropAllButNewest) {
  BoundedQueue<int> q(5);
  for (int i = 0; i < 4; ++i) q.push(i);
  EXPECT_EQ(q.drop_all_but_newest(), 3u);
  EXPECT_EQ(q.pop(), 3);
}

TEST(BackendInbox, GivesImuFirstAndFramesOnlyWhenAsked) {
  BackendInbox<int> inbox(10, 10);
  inbox.push_frame(7);
  ImuSample sample;
  sample.t_ns = 5;
  inbox.push_imu(sample);
  auto a = inbox.pop(true);
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(std::get<ImuSample>(*a).t_ns, 5);
  // Only IMU wanted and none there: closing ends the wait without handing out the frame.
  std::thread closer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    inbox.close();
  });
  EXPECT_FALSE(inbox.pop(false).has_value());
  closer.join();
  auto b = inbox.pop(true);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(std::get<int>(*b), 7);
  EXPECT_FALSE(inbox.pop(true).has_value());
}

TEST(BackendInbox, TakesStaleFramesButTheNewest) {
  BackendInbox<int> inbox(10, 10);
  for (int i = 0; i < 4; ++i) inbox.push_frame(i);
  const auto stale = inbox.take_stale_frames();
  ASSERT_EQ(stale.size(), 3u);
  EXPECT_EQ(stale.front(), 0);
  EXPECT_EQ(std::get<int>(*inbox.pop(true)), 3);
}

}  // namespace
}  // namespace vkvio::odometry
