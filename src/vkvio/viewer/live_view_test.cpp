// SPDX-License-Identifier: BSD-3-Clause
// LiveView over a real socket, with the run's pushes on this thread while the server's thread
// sends (the TSan build runs this binary): a minimal WebSocket client written here, so that the
// test depends on nothing but POSIX sockets.
#include "vkvio/viewer/live_view.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "vkvio/core/error.hpp"

namespace vkvio::viewer {
namespace {

class RawClient {
 public:
  explicit RawClient(uint16_t port) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(port);
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    timeval timeout{10, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0;
  }
  ~RawClient() { close(); }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  [[nodiscard]] bool connected() const { return connected_; }

  /// The HTTP response's head (and whatever followed it) to `request`.
  std::string http(const std::string& request) {
    send_all(request);
    std::string response;
    while (response.find("\r\n\r\n") == std::string::npos) {
      char c = 0;
      if (::recv(fd_, &c, 1, 0) != 1) break;
      response += c;
    }
    return response;
  }
  std::string upgrade(uint16_t port) {
    return http("GET / HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                "Sec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n");
  }
  /// A client frame is masked (RFC 6455); a zero mask keeps the payload as it is.
  void send_text(const std::string& text) {
    std::string frame = {static_cast<char>(0x81)};
    if (text.size() < 126) {
      frame += static_cast<char>(0x80 | text.size());
    } else {
      frame += static_cast<char>(0x80 | 126);
      frame += static_cast<char>(text.size() >> 8);
      frame += static_cast<char>(text.size() & 0xff);
    }
    frame += std::string(4, '\0') + text;
    send_all(frame);
  }
  /// {opcode, payload} of the next frame from the server; opcode 0 when the connection ended.
  std::pair<int, std::vector<uint8_t>> receive() {
    uint8_t head[2];
    if (!read_exact(head, 2)) return {0, {}};
    uint64_t size = head[1] & 0x7f;
    if (size >= 126) {
      uint8_t ext[8];
      const int n = size == 126 ? 2 : 8;
      if (!read_exact(ext, n)) return {0, {}};
      size = 0;
      for (int i = 0; i < n; ++i) size = (size << 8) | ext[i];
    }
    std::vector<uint8_t> payload(size);
    if (!read_exact(payload.data(), size)) return {0, {}};
    return {head[0] & 0x0f, payload};
  }

 private:
  void send_all(const std::string& bytes) {
    ASSERT_EQ(::send(fd_, bytes.data(), bytes.size(), 0), ssize_t(bytes.size()));
  }
  bool read_exact(uint8_t* out, std::size_t n) {
    for (std::size_t got = 0; got < n;) {
      const ssize_t r = ::recv(fd_, out + got, n - got, 0);
      if (r <= 0) return false;
      got += static_cast<std::size_t>(r);
    }
    return true;
  }
  int fd_;
  bool connected_ = false;
};

odometry::FrameResult result_at(int64_t t_ns) {
  odometry::FrameResult r;
  r.t_ns = t_ns;
  r.frontend_times.total_ms = 1.5;
  r.pose.emplace();
  r.pose->t_ns = t_ns;
  r.pose->T_world_imu.translation() = Eigen::Vector3d(0.001 * static_cast<double>(t_ns), 0, 0);
  r.pose->landmarks_world.assign(20, Eigen::Vector3d(1, 2, 3));
  return r;
}

LiveViewOptions any_port() {
  LiveViewOptions options;
  options.transport.port = 0;
  return options;
}

TEST(LiveView, AClientSubscribesAndGetsTheRunsMessagesWhileTheRunPushes) {
  const std::filesystem::path web = std::filesystem::path(testing::TempDir()) / "live_view_web";
  std::filesystem::create_directories(web);
  std::ofstream(web / "index.html") << "<p>page</p>";
  LiveViewOptions options = any_port();
  options.transport.web_root = web.string();
  LiveView view({}, {}, options);
  view.start();
  ASSERT_NE(view.port(), 0);

  RawClient page(view.port());
  ASSERT_TRUE(page.connected());
  const std::string http = page.http("GET / HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_NE(http.find("200 OK"), std::string::npos) << http;
  RawClient outside(view.port());
  EXPECT_NE(outside.http("GET /../secret HTTP/1.1\r\nHost: x\r\n\r\n").find("404"), std::string::npos);

  RawClient client(view.port());
  ASSERT_NE(client.upgrade(view.port()).find("101"), std::string::npos);
  const auto [op1, info] = client.receive();
  EXPECT_EQ(nlohmann::json::parse(info)["op"], "serverInfo");
  const auto [op2, advertise] = client.receive();
  const nlohmann::json channels = nlohmann::json::parse(advertise)["channels"];
  ASSERT_EQ(channels.size(), live_view_topics().size());
  EXPECT_EQ(channels[0]["topic"], "/vkvio/odometry");
  client.send_text(R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":1},{"id":9,"channelId":8}]})");

  std::thread run([&] {  // the run's thread, pushing while the server sends
    for (int i = 1; i <= 200; ++i) {
      view.push_result(result_at(i));
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  });
  int odometry = 0, timing = 0;
  while (odometry < 5 || timing < 5) {
    const auto [opcode, data] = client.receive();
    ASSERT_NE(opcode, 0) << "the connection ended after " << odometry << " odometry messages";
    if (opcode != 2) continue;
    uint32_t subscription = 0;
    std::memcpy(&subscription, data.data() + 1, 4);
    ASSERT_EQ(data[0], 1);
    odometry += subscription == 7;
    timing += subscription == 9;
    EXPECT_TRUE(subscription == 7 || subscription == 9) << subscription;
  }
  run.join();
  view.stop();
}

TEST(LiveView, APortInUseIsAnErrorNamingIt) {
  LiveView first({}, {}, any_port());
  first.start();
  LiveViewOptions same;
  same.transport.port = first.port();
  LiveView second({}, {}, same);
  try {
    second.start();
    FAIL() << "a second server on the same port started";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("port " + std::to_string(first.port())), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("in use"), std::string::npos) << e.what();
  }
}

TEST(LiveView, AClientGoneMidRunNeitherStopsThePushesNorHoldsUpTheEnd) {
  LiveView view({}, {}, any_port());
  view.start();
  auto client = std::make_unique<RawClient>(view.port());
  ASSERT_NE(client->upgrade(view.port()).find("101"), std::string::npos);
  client->send_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1},{"id":2,"channelId":6}]})");
  for (int i = 1; i <= 100; ++i) {
    if (i == 30) client.reset();  // gone without a close handshake
    view.push_result(result_at(i));
    std::this_thread::sleep_for(std::chrono::microseconds(300));
  }
  const auto before = std::chrono::steady_clock::now();
  view.stop();
  EXPECT_LT(std::chrono::steady_clock::now() - before, std::chrono::seconds(3));
}

}  // namespace
}  // namespace vkvio::viewer
