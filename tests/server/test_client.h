// What the server tests share: a quiet in-process server on 127.0.0.1, port 0, and a small
// synchronous HTTP/1.1 client over a real socket (Boost.Beast), with raw sends for malformed
// requests, keep-alive reuse and pipelining. Every socket operation has a generous timeout, so a
// server bug fails a test instead of hanging it.
#pragma once

#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>
#include <zlib.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "planet/server/config.h"
#include "planet/server/server.h"
#include "tile_service.h"

namespace planet::server::testing {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using Headers = std::vector<std::pair<std::string, std::string>>;
using Response = http::response<http::string_body>;
using std::chrono::milliseconds;

// Long enough for any tile on a loaded machine; reached only when something is broken.
inline constexpr milliseconds kIoTimeout{60000};

inline std::shared_ptr<spdlog::logger> QuietLogger() {
  return std::make_shared<spdlog::logger>("server-test",
                                          std::make_shared<spdlog::sinks::null_sink_mt>());
}

// Small and quick: two I/O threads, two workers, a 64 MiB cache.
inline ServerConfig TestConfig() {
  ServerConfig config;
  config.io_threads = 2;
  config.workers = 2;
  config.cache_bytes = size_t{64} << 20;
  return config;
}

// Always on 127.0.0.1 and a free port, whatever `config` says.
inline std::unique_ptr<Server> StartServer(ServerConfig config = TestConfig()) {
  config.address = "127.0.0.1";
  config.port = 0;
  auto server = Server::Start(config, QuietLogger());
  if (!server.ok()) {
    ADD_FAILURE() << "Server::Start: " << server.status().ToString();
    return nullptr;
  }
  return std::move(*server);
}

// A test suite sharing one server (TestConfig), started before its first test and stopped after
// its last: `class MyTest : public SharedServerTest<MyTest> {};`.
template <typename Suite>
class SharedServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { server_ = StartServer().release(); }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  void SetUp() override { ASSERT_NE(server_, nullptr); }
  static uint16_t port() { return server_->port(); }
  static inline Server* server_ = nullptr;
};

// "GET /x HTTP/1.1\r\nHost: ...\r\n...\r\n": a request as bytes, for raw and pipelined sends.
inline std::string RequestText(std::string_view method, std::string_view target,
                               const Headers& headers = {}, std::string_view version = "1.1") {
  std::string text = std::string(method) + " " + std::string(target) + " HTTP/" +
                     std::string(version) + "\r\nHost: 127.0.0.1\r\n";
  for (const auto& [name, value] : headers) text += name + ": " + value + "\r\n";
  return text + "\r\n";
}

class Client {
 public:
  explicit Client(uint16_t port) : stream_(ioc_) {
    stream_.socket().connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port),
                             connect_error_);
  }
  bool connected() const { return !connect_error_; }
  beast::error_code connect_error() const { return connect_error_; }

  beast::error_code SendRaw(std::string_view bytes, milliseconds timeout = kIoTimeout) {
    return Run(timeout, [&](Handler done) {
      net::async_write(stream_, net::buffer(bytes.data(), bytes.size()), std::move(done));
    });
  }
  beast::error_code Send(std::string_view method, std::string_view target,
                         const Headers& headers = {}) {
    return SendRaw(RequestText(method, target, headers));
  }

  // One response; `head`: the answer to a HEAD request (no body whatever Content-Length says).
  beast::error_code Read(Response& out, bool head = false, milliseconds timeout = kIoTimeout) {
    http::response_parser<http::string_body> parser;
    parser.body_limit(std::numeric_limits<std::uint64_t>::max());
    parser.skip(head);
    const beast::error_code ec = Run(timeout, [&](Handler done) {
      http::async_read(stream_, buffer_, parser, std::move(done));
    });
    if (!ec) out = parser.release();
    return ec;
  }

  // Send and Read; a failure of either is a test failure (and an empty response).
  Response Request(std::string_view method, std::string_view target, const Headers& headers = {}) {
    Response response;
    beast::error_code ec = Send(method, target, headers);
    if (!ec) ec = Read(response, method == "HEAD");
    EXPECT_FALSE(ec) << method << " " << target << ": " << ec.message();
    return response;
  }
  Response Get(std::string_view target, const Headers& headers = {}) {
    return Request("GET", target, headers);
  }

  // Reads until the server closes the connection. True if it did (EOF or reset) within
  // `timeout`; `received` gets whatever bytes arrived first.
  bool WaitClosed(milliseconds timeout, std::string* received = nullptr) {
    std::string bytes = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    bool closed = false;
    while (true) {
      const auto left =
          std::chrono::duration_cast<milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) break;
      char chunk[4096];
      size_t n = 0;
      const beast::error_code ec = Run(left, [&](Handler done) {
        stream_.async_read_some(net::buffer(chunk),
                                [&n, done = std::move(done)](beast::error_code e, size_t got) {
                                  n = got;
                                  done(e, got);
                                });
      });
      bytes.append(chunk, n);
      if (ec == beast::error::timeout) break;
      if (ec) {
        closed = true;
        break;
      }
    }
    if (received != nullptr) *received = std::move(bytes);
    return closed;
  }

  // Half-closes: the server reads end-of-stream after what was sent.
  void ShutdownSend() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
  }

  void Close() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
    stream_.socket().close(ignored);
  }

 private:
  using Handler = std::function<void(beast::error_code, size_t)>;

  // Starts one asynchronous operation and runs it to completion or `timeout` (which closes the
  // socket, as beast::tcp_stream does, and reports beast::error::timeout).
  beast::error_code Run(milliseconds timeout, const std::function<void(Handler)>& initiate) {
    beast::error_code result;
    stream_.expires_after(timeout);
    initiate([&result](beast::error_code ec, size_t) { result = ec; });
    ioc_.restart();
    ioc_.run();
    return result;
  }

  net::io_context ioc_;
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  beast::error_code connect_error_;
};

// Raw bytes on a fresh connection: one answer, which must say it closes, then the server must close
// the connection with nothing after that answer (a failure of either is a test failure).
inline Response RawThenClosed(uint16_t port, const std::string& raw) {
  Client client(port);
  EXPECT_FALSE(client.SendRaw(raw));
  Response r;
  const beast::error_code ec = client.Read(r);
  EXPECT_FALSE(ec) << ec.message();
  EXPECT_FALSE(r.keep_alive());
  std::string after;
  EXPECT_TRUE(client.WaitClosed(kIoTimeout, &after));
  EXPECT_EQ(after, "") << "a second answer: the rest was read as another request";
  return r;
}

// One request on a fresh connection.
inline Response Fetch(uint16_t port, std::string_view target, const Headers& headers = {},
                      std::string_view method = "GET") {
  Client client(port);
  EXPECT_TRUE(client.connected()) << client.connect_error().message();
  return client.Request(method, target, headers);
}

inline std::string HeaderOf(const Response& response, std::string_view name) {
  return std::string(response[beast::string_view(name.data(), name.size())]);
}

// The value of one series ("planet_generations_total", or with its labels) in a Prometheus text
// exposition; NaN if absent.
inline double MetricValue(std::string_view text, std::string_view series) {
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(start, end - start);
    if (line.size() > series.size() && line.substr(0, series.size()) == series &&
        line[series.size()] == ' ') {
      return std::stod(std::string(line.substr(series.size() + 1)));
    }
    start = end + 1;
  }
  return std::nan("");
}

inline double ScrapeMetric(uint16_t port, std::string_view series) {
  return MetricValue(Fetch(port, "/metrics").body(), series);
}

// gunzip; empty on failure (an empty input never decompresses to an empty output here).
inline std::string Gunzip(std::string_view bytes) {
  z_stream stream{};
  if (inflateInit2(&stream, 15 + 16) != Z_OK) return {};
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  stream.avail_in = static_cast<uInt>(bytes.size());
  std::string out;
  int result = Z_OK;
  while (result == Z_OK) {
    char chunk[16384];
    stream.next_out = reinterpret_cast<Bytef*>(chunk);
    stream.avail_out = sizeof chunk;
    result = inflate(&stream, Z_NO_FLUSH);
    out.append(chunk, sizeof chunk - stream.avail_out);
  }
  inflateEnd(&stream);
  return result == Z_STREAM_END ? out : std::string();
}

}  // namespace planet::server::testing
