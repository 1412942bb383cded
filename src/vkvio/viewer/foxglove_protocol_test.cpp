// SPDX-License-Identifier: BSD-3-Clause
// The Foxglove protocol pieces as a client sees them: texts a client parses, the binary frame it
// decodes, subscriptions made and removed, and a status back for every bad request.
#include "vkvio/viewer/foxglove_protocol.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>

namespace vkvio::viewer {
namespace {

std::vector<FoxgloveChannel> channels() {
  return {{1, "/vkvio/odometry", "cdr", "nav_msgs/msg/Odometry", "std_msgs/Header header\n", "ros2msg"},
          {2, "/tf", "cdr", "tf2_msgs/msg/TFMessage", "x", "ros2msg"}};
}

TEST(FoxgloveProtocol, AdvertiseAndServerInfoAreWhatAClientParses) {
  const auto info = nlohmann::json::parse(foxglove_server_info("vkvio", "run-1"));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["sessionId"], "run-1");
  EXPECT_TRUE(info["capabilities"].is_array());
  const auto advertise = nlohmann::json::parse(foxglove_advertise(channels()));
  EXPECT_EQ(advertise["op"], "advertise");
  ASSERT_EQ(advertise["channels"].size(), 2u);
  EXPECT_EQ(advertise["channels"][0]["id"], 1);
  EXPECT_EQ(advertise["channels"][0]["schemaName"], "nav_msgs/msg/Odometry");
  EXPECT_EQ(advertise["channels"][0]["schemaEncoding"], "ros2msg");
  EXPECT_EQ(advertise["channels"][0]["schema"], "std_msgs/Header header\n");
  EXPECT_EQ(kFoxgloveSubprotocol, "foxglove.websocket.v1");
}

TEST(FoxgloveProtocol, MessageDataFrameDecodes) {
  const std::vector<uint8_t> payload = {0, 1, 0, 0, 42};
  const std::vector<uint8_t> frame = foxglove_message_data(7, 1'234'567'890'123ull, payload);
  ASSERT_EQ(frame.size(), 13u + payload.size());
  EXPECT_EQ(frame[0], 0x01);
  uint32_t subscription = 0;
  uint64_t t_ns = 0;
  std::memcpy(&subscription, frame.data() + 1, 4);
  std::memcpy(&t_ns, frame.data() + 5, 8);
  EXPECT_EQ(subscription, 7u);
  EXPECT_EQ(t_ns, 1'234'567'890'123ull);
  EXPECT_EQ(std::vector<uint8_t>(frame.begin() + 13, frame.end()), payload);
}

TEST(FoxgloveProtocol, SubscribeUnsubscribeAndBadRequestsGetAStatus) {
  FoxgloveSession session(channels());
  EXPECT_EQ(session.handle(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":1},{"id":5,"channelId":1}]})"),
            "");
  EXPECT_EQ(session.subscriptions_of(1), (std::vector<uint32_t>{0, 5}));
  EXPECT_TRUE(session.subscriptions_of(2).empty());
  EXPECT_EQ(session.handle(R"({"op":"unsubscribe","subscriptionIds":[0]})"), "");
  EXPECT_EQ(session.subscriptions_of(1), (std::vector<uint32_t>{5}));
  for (const char* bad :
       {"not json", "[1]", R"({"op":"subscribe"})", R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
        R"({"op":"subscribe","subscriptions":[{"id":9,"channelId":99}]})",
        R"({"op":"subscribe","subscriptions":[{"id":5,"channelId":2}]})", R"({"op":"clientAdvertise"})"}) {
    const auto reply = nlohmann::json::parse(session.handle(bad));
    EXPECT_EQ(reply["op"], "status") << bad;
    EXPECT_EQ(reply["level"], 2) << bad;
    EXPECT_FALSE(reply["message"].get<std::string>().empty()) << bad;
  }
  EXPECT_NE(nlohmann::json::parse(
                session.handle(R"({"op":"subscribe","subscriptions":[{"id":9,"channelId":99}]})"))["message"]
                .get<std::string>()
                .find("channel 99 is not advertised"),
            std::string::npos);
}

}  // namespace
}  // namespace vkvio::viewer
