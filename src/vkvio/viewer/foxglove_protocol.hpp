// SPDX-License-Identifier: BSD-3-Clause
// The Foxglove WebSocket protocol (subprotocol "foxglove.websocket.v1", open specification at
// github.com/foxglove/ws-protocol), the part a live VkVIO needs as a server: the serverInfo and
// advertise texts, the binary Message Data frame, and the client's subscribe/unsubscribe, with
// each connection's subscriptions. No transport here: foxglove_server.hpp carries these over the
// viewer's WebSocket transport (docs/viewer.md).
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vkvio::viewer {

inline constexpr std::string_view kFoxgloveSubprotocol = "foxglove.websocket.v1";

struct FoxgloveChannel {
  uint32_t id = 0;
  std::string topic;
  std::string encoding;         ///< "cdr"
  std::string schema_name;      ///< "nav_msgs/msg/Odometry"
  std::string schema;           ///< the ros2msg text
  std::string schema_encoding;  ///< "ros2msg"
};

/// {"op":"serverInfo",...}: no optional capabilities; `session_id` lets a client tell runs apart.
std::string foxglove_server_info(std::string_view name, std::string_view session_id);
/// {"op":"advertise","channels":[...]}.
std::string foxglove_advertise(const std::vector<FoxgloveChannel>& channels);
/// Binary Message Data: opcode 0x01, uint32 subscription id, uint64 time (ns), the payload (LE).
std::vector<uint8_t> foxglove_message_data(uint32_t subscription_id, uint64_t t_ns, std::span<const uint8_t> payload);

/// One client's subscriptions. handle() takes a text message of the client; it returns an empty
/// string or a status text to send back ({"op":"status","level":2,...}) for a malformed message,
/// an unknown channel or a repeated subscription id, so a bad client gets told rather than dropped.
class FoxgloveSession {
 public:
  explicit FoxgloveSession(const std::vector<FoxgloveChannel>& channels);
  std::string handle(std::string_view text);
  /// Subscription ids of `channel_id` (empty: nobody listens, the message need not be made).
  [[nodiscard]] std::vector<uint32_t> subscriptions_of(uint32_t channel_id) const;

 private:
  std::vector<uint32_t> channel_ids_;
  std::map<uint32_t, uint32_t> channel_of_subscription_;
};

}  // namespace vkvio::viewer
