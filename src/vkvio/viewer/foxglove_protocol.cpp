// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/viewer/foxglove_protocol.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>

namespace vkvio::viewer {
namespace {

std::string status(std::string_view message) {
  return nlohmann::json{{"op", "status"}, {"level", 2}, {"message", message}}.dump();
}

}  // namespace

std::string foxglove_server_info(std::string_view name, std::string_view session_id) {
  return nlohmann::json{{"op", "serverInfo"},
                        {"name", name},
                        {"capabilities", nlohmann::json::array()},
                        {"supportedEncodings", nlohmann::json::array()},
                        {"metadata", nlohmann::json::object()},
                        {"sessionId", session_id}}
      .dump();
}

std::string foxglove_advertise(const std::vector<FoxgloveChannel>& channels) {
  nlohmann::json list = nlohmann::json::array();
  for (const FoxgloveChannel& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  }
  return nlohmann::json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::vector<uint8_t> foxglove_message_data(uint32_t subscription_id, uint64_t t_ns, std::span<const uint8_t> payload) {
  std::vector<uint8_t> frame(13 + payload.size());
  frame[0] = 0x01;
  std::memcpy(frame.data() + 1, &subscription_id, 4);  // little-endian hosts only, as the rest of VkVIO
  std::memcpy(frame.data() + 5, &t_ns, 8);
  if (!payload.empty()) std::memcpy(frame.data() + 13, payload.data(), payload.size());
  return frame;
}

FoxgloveSession::FoxgloveSession(const std::vector<FoxgloveChannel>& channels) {
  for (const FoxgloveChannel& c : channels) channel_ids_.push_back(c.id);
}

std::string FoxgloveSession::handle(std::string_view text) {
  const nlohmann::json message = nlohmann::json::parse(text, nullptr, false);
  if (message.is_discarded() || !message.is_object() || !message.contains("op") || !message["op"].is_string()) {
    return status("not a protocol message (expected a JSON object with \"op\")");
  }
  const std::string op = message["op"].get<std::string>();
  const auto u32 = [](const nlohmann::json& v) { return v.is_number_unsigned() && v.get<uint64_t>() <= UINT32_MAX; };
  if (op == "subscribe") {
    if (!message.contains("subscriptions") || !message["subscriptions"].is_array()) {
      return status("subscribe: expected \"subscriptions\": [{\"id\", \"channelId\"}, ...]");
    }
    for (const nlohmann::json& s : message["subscriptions"]) {
      if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !u32(s["id"]) || !u32(s["channelId"])) {
        return status("subscribe: each subscription needs an unsigned \"id\" and \"channelId\"");
      }
      const auto id = s["id"].get<uint32_t>();
      const auto channel = s["channelId"].get<uint32_t>();
      if (std::find(channel_ids_.begin(), channel_ids_.end(), channel) == channel_ids_.end()) {
        return status(fmt::format("subscribe: channel {} is not advertised", channel));
      }
      if (channel_of_subscription_.count(id) != 0)
        return status(fmt::format("subscribe: subscription id {} is in use", id));
      channel_of_subscription_[id] = channel;
    }
    return {};
  }
  if (op == "unsubscribe") {
    if (!message.contains("subscriptionIds") || !message["subscriptionIds"].is_array()) {
      return status("unsubscribe: expected \"subscriptionIds\": [...]");
    }
    for (const nlohmann::json& id : message["subscriptionIds"]) {
      if (u32(id)) channel_of_subscription_.erase(id.get<uint32_t>());
    }
    return {};
  }
  return status(fmt::format("operation '{}' is not supported by this server", op));
}

std::vector<uint32_t> FoxgloveSession::subscriptions_of(uint32_t channel_id) const {
  std::vector<uint32_t> ids;
  for (const auto& [id, channel] : channel_of_subscription_) {
    if (channel == channel_id) ids.push_back(id);
  }
  return ids;
}

}  // namespace vkvio::viewer
