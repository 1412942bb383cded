// SPDX-License-Identifier: BSD-3-Clause
// The live viewer's network end: one TCP port that serves a folder of static files over HTTP (the
// web page) and accepts WebSocket connections (the page, Foxglove Studio), on a thread of its own.
// Built on websocketpp over standalone asio; this header uses only the standard library because
// its implementation is compiled as C++17 (module.cmake says why), and it knows nothing of the
// Foxglove protocol (foxglove_server.hpp speaks that over it).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace vkvio::viewer {

struct TransportOptions {
  /// The address to listen on: loopback unless a user asks for more (`--view-host`).
  std::string host = "127.0.0.1";
  uint16_t port = 8765;  ///< 0: any free port (tests); port() says which
  /// Served at "/" (index.html) and below; empty or missing: a one-page note saying so.
  std::string web_root;
  /// A WebSocket handshake offering other subprotocols is refused (Foxglove's clients offer this one).
  std::string subprotocol;
  /// A connection with more than this many bytes not yet sent gets no new binary message until
  /// it has caught up: a slow client loses view frames instead of growing the process's memory.
  std::size_t max_buffered_bytes = std::size_t{4} << 20;
  /// How often on_tick runs on the transport's thread.
  std::chrono::milliseconds tick_period{40};
};

class WebSocketTransport {
 public:
  using ConnectionId = uint64_t;
  struct Handlers {
    std::function<void(ConnectionId)> on_open;
    std::function<void(ConnectionId)> on_close;
    std::function<void(ConnectionId, const std::string&)> on_text;
    std::function<void()> on_tick;
  };

  WebSocketTransport(TransportOptions options, Handlers handlers);
  ~WebSocketTransport();  ///< stop()
  WebSocketTransport(const WebSocketTransport&) = delete;
  WebSocketTransport& operator=(const WebSocketTransport&) = delete;

  /// Binds and listens, then starts the thread. Throws std::runtime_error with a one-line message
  /// naming the address and port when it cannot listen (in use, not an address of this machine).
  void start();
  /// Closes every connection and joins the thread; idempotent.
  void stop();
  /// The port listened on (the one chosen by the system when options.port was 0).
  [[nodiscard]] uint16_t port() const;

  // On the transport's thread only (inside a handler):
  void send_text(ConnectionId connection, const std::string& text);
  /// False when the message was dropped because the client has not caught up (max_buffered_bytes).
  bool send_binary(ConnectionId connection, const void* data, std::size_t size);
  [[nodiscard]] std::size_t num_connections() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vkvio::viewer
