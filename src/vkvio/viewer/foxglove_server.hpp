// SPDX-License-Identifier: BSD-3-Clause
// The Foxglove WebSocket protocol (foxglove_protocol.hpp) served over the viewer's transport: each
// client gets serverInfo and the advertised channels on connecting, subscribes to what it wants
// and receives binary Message Data for those channels only. A client that subscribes to a channel
// gets that channel's last message at once, so a page opened mid-run (or after it) shows the path,
// the ground truth and the cameras without waiting. Messages are made on the server's thread
// (on_tick) or queued to it from any thread (enqueue); nothing here waits on a client.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "vkvio/viewer/foxglove_protocol.hpp"
#include "vkvio/viewer/websocket_transport.hpp"

namespace vkvio::viewer {

class FoxgloveServer {
 public:
  /// Runs every tick on the server's thread: the place to make and publish() view messages.
  using TickHandler = std::function<void(FoxgloveServer&)>;

  FoxgloveServer(std::vector<FoxgloveChannel> channels, TransportOptions options, std::string session_name,
                 TickHandler on_tick = {});
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  /// Listens and starts the server's thread. Throws vkvio::Error naming the port when it cannot.
  void start();
  void stop();
  [[nodiscard]] uint16_t port() const { return transport_.port(); }
  [[nodiscard]] const std::vector<FoxgloveChannel>& channels() const { return channels_; }

  /// Any thread: publishes at the next tick. Beyond `kMaxQueuedBytes` waiting, the message is
  /// dropped (counted): a stalled server thread must not grow memory without end.
  void enqueue(uint32_t channel_id, uint64_t t_ns, std::vector<uint8_t> payload);

  // On the server's thread (inside the tick handler):
  [[nodiscard]] bool has_subscribers(uint32_t channel_id) const;
  /// To every subscriber of the channel; remembered as the channel's last message.
  void publish(uint32_t channel_id, uint64_t t_ns, std::span<const uint8_t> payload);
  /// Messages not sent because a client had not caught up, or the queue was full.
  [[nodiscard]] uint64_t dropped_messages() const;
  [[nodiscard]] std::size_t num_clients() const { return sessions_.size(); }

  static constexpr std::size_t kMaxQueuedBytes = std::size_t{64} << 20;

 private:
  struct Queued {
    uint32_t channel_id;
    uint64_t t_ns;
    std::vector<uint8_t> payload;
  };
  struct LastMessage {
    uint64_t t_ns = 0;
    std::vector<uint8_t> payload;
  };
  void opened(WebSocketTransport::ConnectionId connection);
  void received(WebSocketTransport::ConnectionId connection, const std::string& text);
  void tick();
  void send(WebSocketTransport::ConnectionId connection, uint32_t subscription_id, uint64_t t_ns,
            std::span<const uint8_t> payload);

  std::vector<FoxgloveChannel> channels_;
  std::string session_name_;
  TickHandler on_tick_;
  std::map<WebSocketTransport::ConnectionId, FoxgloveSession> sessions_;
  std::map<uint32_t, LastMessage> last_;
  std::atomic<uint64_t> dropped_{0};
  std::mutex queue_mutex_;
  std::vector<Queued> queue_;
  std::size_t queued_bytes_ = 0;
  WebSocketTransport transport_;  // last: its thread uses the members above
};

/// The channels of a run's view messages (docs/viewer.md): the MCAP export's topics and types,
/// plus /vkvio/ground_truth (nav_msgs/Path). Ids are 1, 2, ... in the order of `topics_and_types`.
std::vector<FoxgloveChannel> ros2_channels(const std::vector<std::pair<std::string, std::string>>& topics_and_types);

}  // namespace vkvio::viewer
