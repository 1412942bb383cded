// SPDX-License-Identifier: BSD-3-Clause
// Compiled as C++17 (module.cmake): websocketpp 0.8's headers are not C++20.
#include "vkvio/viewer/websocket_transport.hpp"

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace vkvio::viewer {
namespace {

using Server = websocketpp::server<websocketpp::config::asio>;
namespace fs = std::filesystem;

std::string content_type_of(const fs::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  return "application/octet-stream";
}

/// The file of `resource` ("/a/b.js?x") under `root`, or an empty path for anything outside it
/// (no "..", no hidden files: the folder is served, nothing beside it).
fs::path file_of(const fs::path& root, const std::string& resource) {
  std::string path = resource.substr(0, resource.find_first_of("?#"));
  if (path.empty() || path == "/") path = "/index.html";
  const fs::path relative = fs::path(path).relative_path();
  for (const fs::path& part : relative) {
    const std::string name = part.string();
    if (name.empty() || name[0] == '.') return {};
  }
  return root / relative;
}

void warn(const std::string& line) { std::fprintf(stderr, "warning: viewer: %s\n", line.c_str()); }

}  // namespace

class WebSocketTransport::Impl {
 public:
  Impl(TransportOptions options, Handlers handlers) : options_(std::move(options)), handlers_(std::move(handlers)) {
    server_.clear_access_channels(websocketpp::log::alevel::all);
    server_.clear_error_channels(websocketpp::log::elevel::all);
    server_.init_asio();
    server_.set_reuse_addr(true);  // a restart right after a run must not wait out TIME_WAIT
    server_.set_validate_handler([this](websocketpp::connection_hdl hdl) { return validate(hdl); });
    server_.set_http_handler([this](websocketpp::connection_hdl hdl) { serve_file(hdl); });
    server_.set_open_handler([this](websocketpp::connection_hdl hdl) { opened(hdl); });
    server_.set_close_handler([this](websocketpp::connection_hdl hdl) { closed(hdl); });
    server_.set_fail_handler([](websocketpp::connection_hdl) {});
    server_.set_message_handler([this](websocketpp::connection_hdl hdl, Server::message_ptr message) {
      if (message->get_opcode() != websocketpp::frame::opcode::text) return;  // clients do not publish here
      const auto it = ids_.find(hdl);
      if (it != ids_.end())
        guarded("a client's message", [&] { handlers_.on_text(it->second, message->get_payload()); });
    });
  }

  void start() {
    std::error_code ec;
    const asio::ip::address address = asio::ip::make_address(options_.host, ec);
    if (ec) throw std::runtime_error("'" + options_.host + "' is not an IP address to listen on");
    server_.listen(asio::ip::tcp::endpoint(address, options_.port), ec);
    if (ec) {
      throw std::runtime_error("cannot listen on " + options_.host + " port " + std::to_string(options_.port) + ": " +
                               ec.message() + (ec == asio::error::address_in_use ? " (choose another port)" : ""));
    }
    const asio::ip::tcp::endpoint local = server_.get_local_endpoint(ec);
    if (ec) throw std::runtime_error("port " + std::to_string(options_.port) + ": " + ec.message());
    port_ = local.port();
    server_.start_accept(ec);
    if (ec) throw std::runtime_error("port " + std::to_string(port_) + ": cannot accept: " + ec.message());
    timer_ = std::make_unique<asio::steady_timer>(server_.get_io_service());
    schedule_tick();
    thread_ = std::thread([this] {
      try {
        server_.run();
      } catch (const std::exception& e) {
        warn(std::string("the server stopped: ") + e.what());
      }
    });
  }

  void stop() {
    if (!thread_.joinable()) return;
    asio::post(server_.get_io_service(), [this] {
      std::error_code ec;
      server_.stop_listening(ec);
      if (timer_) timer_->cancel();
      for (const auto& [hdl, id] : ids_) server_.close(hdl, websocketpp::close::status::going_away, "run ended", ec);
      // A client that does not answer the close handshake must not hold the program up.
      auto grace = std::make_shared<asio::steady_timer>(server_.get_io_service(), std::chrono::milliseconds(300));
      grace->async_wait([this, grace](const std::error_code&) { server_.stop(); });
    });
    thread_.join();
  }

  [[nodiscard]] uint16_t port() const { return port_; }

  void send_text(ConnectionId connection, const std::string& text) {
    std::error_code ec;
    if (auto hdl = handle_of(connection)) server_.send(*hdl, text, websocketpp::frame::opcode::text, ec);
  }

  bool send_binary(ConnectionId connection, const void* data, std::size_t size) {
    const auto hdl = handle_of(connection);
    if (!hdl) return false;
    std::error_code ec;
    const Server::connection_ptr con = server_.get_con_from_hdl(*hdl, ec);
    if (ec || con->get_buffered_amount() > options_.max_buffered_bytes) return false;
    ec = con->send(data, size, websocketpp::frame::opcode::binary);
    return !ec;
  }

  [[nodiscard]] std::size_t num_connections() const { return ids_.size(); }

 private:
  template <typename F>
  void guarded(const char* what, F&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      warn(std::string(what) + ": " + e.what());
    }
  }

  std::optional<websocketpp::connection_hdl> handle_of(ConnectionId connection) const {
    for (const auto& [hdl, id] : ids_) {
      if (id == connection) return hdl;
    }
    return std::nullopt;
  }

  bool validate(websocketpp::connection_hdl hdl) {
    const Server::connection_ptr con = server_.get_con_from_hdl(hdl);
    for (const std::string& offered : con->get_requested_subprotocols()) {
      if (offered == options_.subprotocol) {
        con->select_subprotocol(offered);
        return true;
      }
    }
    con->set_status(websocketpp::http::status_code::bad_request);
    con->set_body("this server speaks the WebSocket subprotocol " + options_.subprotocol + " only\n");
    return false;
  }

  void serve_file(websocketpp::connection_hdl hdl) {
    const Server::connection_ptr con = server_.get_con_from_hdl(hdl);
    con->append_header("Cache-Control", "no-cache");
    const fs::path root = options_.web_root;
    const fs::path file = root.empty() ? fs::path() : file_of(root, con->get_resource());
    std::error_code ec;
    if (!file.empty() && fs::is_regular_file(file, ec)) {
      std::ifstream in(file, std::ios::binary);
      std::ostringstream body;
      body << in.rdbuf();
      con->append_header("Content-Type", content_type_of(file));
      con->set_body(body.str());
      con->set_status(websocketpp::http::status_code::ok);
      return;
    }
    con->append_header("Content-Type", "text/plain; charset=utf-8");
    if (root.empty() || !fs::is_regular_file(root / "index.html", ec)) {
      // The server still speaks the Foxglove protocol; only the page is missing.
      con->set_body("VkVIO viewer: the web page's folder was not found (" +
                    (root.empty() ? std::string("none given") : root.string()) +
                    "): set VKVIO_WEB_DIR to web/viewer of the source tree. Foxglove Studio can still connect "
                    "to ws://" +
                    options_.host + ":" + std::to_string(port_) + " (docs/viewer.md).\n");
    } else {
      con->set_body("not found: " + con->get_resource() + "\n");
    }
    con->set_status(websocketpp::http::status_code::not_found);
  }

  void opened(websocketpp::connection_hdl hdl) {
    const ConnectionId id = next_id_++;
    ids_[hdl] = id;
    if (handlers_.on_open) guarded("a client connecting", [&] { handlers_.on_open(id); });
  }

  void closed(websocketpp::connection_hdl hdl) {
    const auto it = ids_.find(hdl);
    if (it == ids_.end()) return;
    const ConnectionId id = it->second;
    ids_.erase(it);
    if (handlers_.on_close) guarded("a client leaving", [&] { handlers_.on_close(id); });
  }

  void schedule_tick() {
    timer_->expires_after(options_.tick_period);
    timer_->async_wait([this](const std::error_code& ec) {
      if (ec) return;  // cancelled: stopping
      if (handlers_.on_tick) guarded("sending view frames", [&] { handlers_.on_tick(); });
      schedule_tick();
    });
  }

  TransportOptions options_;
  Handlers handlers_;
  Server server_;
  std::unique_ptr<asio::steady_timer> timer_;
  std::map<websocketpp::connection_hdl, ConnectionId, std::owner_less<websocketpp::connection_hdl>> ids_;
  ConnectionId next_id_ = 1;
  uint16_t port_ = 0;
  std::thread thread_;
};

WebSocketTransport::WebSocketTransport(TransportOptions options, Handlers handlers)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(handlers))) {}
WebSocketTransport::~WebSocketTransport() { stop(); }
void WebSocketTransport::start() { impl_->start(); }
void WebSocketTransport::stop() { impl_->stop(); }
uint16_t WebSocketTransport::port() const { return impl_->port(); }
void WebSocketTransport::send_text(ConnectionId connection, const std::string& text) {
  impl_->send_text(connection, text);
}
bool WebSocketTransport::send_binary(ConnectionId connection, const void* data, std::size_t size) {
  return impl_->send_binary(connection, data, size);
}
std::size_t WebSocketTransport::num_connections() const { return impl_->num_connections(); }

}  // namespace vkvio::viewer
