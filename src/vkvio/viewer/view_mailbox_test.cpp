// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/viewer/view_mailbox.hpp"

#include <gtest/gtest.h>

namespace vkvio::viewer {
namespace {

odometry::FrameResult result_at(int64_t t_ns, int num_landmarks) {
  odometry::FrameResult r;
  r.t_ns = t_ns;
  r.pose.emplace();
  r.pose->t_ns = t_ns;
  r.pose->landmarks_world.assign(static_cast<std::size_t>(num_landmarks), Eigen::Vector3d::Constant(1.0));
  return r;
}

Image16 image_of(uint16_t value) { return Image16(4, 3, value); }

TEST(ViewMailbox, KeepsEveryLightResultAndOnlyTheNewestLandmarks) {
  ViewMailbox mailbox;
  for (int i = 1; i <= 3; ++i) mailbox.push_result(result_at(i * 100, i * 10));
  ViewMailbox::Taken taken = mailbox.take();
  ASSERT_EQ(taken.results.size(), 3u);
  EXPECT_EQ(taken.results[2].t_ns, 300);
  EXPECT_TRUE(taken.results[0].pose->landmarks_world.empty());  // stripped: the heavy part
  EXPECT_EQ(taken.landmarks_world.size(), 30u);
  EXPECT_EQ(taken.landmarks_t_ns, 300);
  EXPECT_EQ(mailbox.dropped(), 0u);  // older window snapshots are superseded, not lost
  taken = mailbox.take();
  EXPECT_TRUE(taken.results.empty());
  EXPECT_EQ(taken.landmarks_t_ns, -1);
}

TEST(ViewMailbox, BoundsTheResultsWaiting) {
  ViewMailbox mailbox(4);
  for (int i = 0; i < 10; ++i) mailbox.push_result(result_at(i, 0));
  const ViewMailbox::Taken taken = mailbox.take();
  ASSERT_EQ(taken.results.size(), 4u);
  EXPECT_EQ(taken.results.front().t_ns, 6);  // the oldest went
}

TEST(ViewMailbox, CopiesImagesOnlyWhileWantedAndPairsThemWithTheirResult) {
  ViewMailbox mailbox;
  mailbox.push_image(100, image_of(1));
  mailbox.push_result(result_at(100, 0));
  EXPECT_FALSE(mailbox.take().image) << "nobody watches: no copy";

  mailbox.set_images_wanted(true);
  mailbox.push_image(200, image_of(2));
  mailbox.push_image(300, image_of(3));  // the pipeline runs ahead of its results
  mailbox.push_result(result_at(200, 0));
  ViewMailbox::Taken taken = mailbox.take();
  ASSERT_TRUE(taken.image);
  EXPECT_EQ(taken.image_t_ns, 200);
  EXPECT_EQ((*taken.image)(0, 0), 2);
  mailbox.push_result(result_at(300, 0));
  taken = mailbox.take();
  ASSERT_TRUE(taken.image);
  EXPECT_EQ((*taken.image)(0, 0), 3);
  EXPECT_EQ(mailbox.dropped(), 0u);

  mailbox.push_image(400, image_of(4));
  mailbox.push_result(result_at(400, 0));
  mailbox.push_image(500, image_of(5));
  mailbox.push_result(result_at(500, 0));  // the viewer did not look in between: 400 is dropped
  taken = mailbox.take();
  EXPECT_EQ((*taken.image)(0, 0), 5);
  EXPECT_EQ(mailbox.dropped(), 0u);
}

}  // namespace
}  // namespace vkvio::viewer
