// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/viewer/foxglove_server.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <set>
#include <stdexcept>

#include "vkvio/core/error.hpp"
#include "vkvio/io/ros2_schemas.hpp"

namespace vkvio::viewer {

std::vector<FoxgloveChannel> ros2_channels(const std::vector<std::pair<std::string, std::string>>& topics_and_types) {
  std::vector<FoxgloveChannel> channels;
  for (const auto& [topic, type] : topics_and_types) {
    const auto id = static_cast<uint32_t>(channels.size() + 1);
    channels.push_back({id, topic, "cdr", type, io::ros2msg_schema(type), "ros2msg"});
  }
  return channels;
}

FoxgloveServer::FoxgloveServer(std::vector<FoxgloveChannel> channels, TransportOptions options,
                               std::string session_name, TickHandler on_tick)
    : channels_(std::move(channels)),
      session_name_(std::move(session_name)),
      on_tick_(std::move(on_tick)),
      transport_(
          [&] {
            options.subprotocol = std::string(kFoxgloveSubprotocol);
            return options;
          }(),
          {[this](auto connection) { opened(connection); }, [this](auto connection) { sessions_.erase(connection); },
           [this](auto connection, const std::string& text) { received(connection, text); }, [this] { tick(); }}) {}

FoxgloveServer::~FoxgloveServer() { stop(); }

void FoxgloveServer::start() {
  try {
    transport_.start();
  } catch (const std::runtime_error& e) {
    throw make_error("viewer: {}", e.what());
  }
}

void FoxgloveServer::stop() { transport_.stop(); }

void FoxgloveServer::opened(WebSocketTransport::ConnectionId connection) {
  sessions_.emplace(connection, FoxgloveSession(channels_));
  transport_.send_text(connection, foxglove_server_info("VkVIO", session_name_));
  transport_.send_text(connection, foxglove_advertise(channels_));
}

void FoxgloveServer::received(WebSocketTransport::ConnectionId connection, const std::string& text) {
  const auto it = sessions_.find(connection);
  if (it == sessions_.end()) return;
  FoxgloveSession& session = it->second;
  std::set<uint32_t> before;
  for (const FoxgloveChannel& c : channels_) {
    for (uint32_t id : session.subscriptions_of(c.id)) before.insert(id);
  }
  const std::string reply = session.handle(text);
  if (!reply.empty()) transport_.send_text(connection, reply);
  // The channel's last message to each new subscription: the state so far, at once.
  for (const FoxgloveChannel& c : channels_) {
    const auto last = last_.find(c.id);
    if (last == last_.end()) continue;
    for (uint32_t id : session.subscriptions_of(c.id)) {
      if (before.count(id) == 0) send(connection, id, last->second.t_ns, last->second.payload);
    }
  }
}

void FoxgloveServer::enqueue(uint32_t channel_id, uint64_t t_ns, std::vector<uint8_t> payload) {
  std::lock_guard lock(queue_mutex_);
  if (queued_bytes_ + payload.size() > kMaxQueuedBytes) {
    ++dropped_;
    return;
  }
  queued_bytes_ += payload.size();
  queue_.push_back({channel_id, t_ns, std::move(payload)});
}

void FoxgloveServer::tick() {
  std::vector<Queued> queued;
  {
    std::lock_guard lock(queue_mutex_);
    queued.swap(queue_);
    queued_bytes_ = 0;
  }
  for (const Queued& q : queued) publish(q.channel_id, q.t_ns, q.payload);
  if (on_tick_) on_tick_(*this);
}

bool FoxgloveServer::has_subscribers(uint32_t channel_id) const {
  return std::any_of(sessions_.begin(), sessions_.end(),
                     [&](const auto& s) { return !s.second.subscriptions_of(channel_id).empty(); });
}

void FoxgloveServer::publish(uint32_t channel_id, uint64_t t_ns, std::span<const uint8_t> payload) {
  LastMessage& last = last_[channel_id];
  last.t_ns = t_ns;
  last.payload.assign(payload.begin(), payload.end());
  for (const auto& [connection, session] : sessions_) {
    for (uint32_t id : session.subscriptions_of(channel_id)) send(connection, id, t_ns, payload);
  }
}

void FoxgloveServer::send(WebSocketTransport::ConnectionId connection, uint32_t subscription_id, uint64_t t_ns,
                          std::span<const uint8_t> payload) {
  const std::vector<uint8_t> frame = foxglove_message_data(subscription_id, t_ns, payload);
  if (!transport_.send_binary(connection, frame.data(), frame.size())) ++dropped_;
}

uint64_t FoxgloveServer::dropped_messages() const { return dropped_.load(); }

}  // namespace vkvio::viewer
