// A small synchronous WebSocket client for the stream tests (proto/STREAM.md), over a real socket
// on 127.0.0.1; every operation has a timeout, so a server bug fails a test instead of hanging it.
#pragma once

#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>
#include <optional>

#include "planet/proto/stream.h"
#include "test_client.h"

namespace planet::server::testing {

namespace websocket = beast::websocket;
using Json = nlohmann::json;

struct Frame {
  bool binary = false;
  std::string data;
  Json json() const { return Json::parse(data, nullptr, false); }
  proto::StreamTileHeader header() const {
    auto h = proto::DecodeStreamTileHeader(data);
    EXPECT_TRUE(h.ok()) << h.status().ToString();
    return h.ok() ? *h : proto::StreamTileHeader{};
  }
  std::string tile_bytes() const { return data.substr(proto::kStreamHeaderBytes); }
};

class StreamClient {
 public:
  // `receive_buffer`: a small socket receive buffer (bytes), for clients that stop reading.
  explicit StreamClient(uint16_t port, const std::string& target = "/v1/planets/0/stream",
                        int receive_buffer = 0)
      : ws_(ioc_) {
    auto& socket = beast::get_lowest_layer(ws_).socket();
    socket.open(tcp::v4());
    if (receive_buffer > 0)
      socket.set_option(net::socket_base::receive_buffer_size(receive_buffer));
    socket.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port), error_);
    if (error_) return;
    error_ = Run(kIoTimeout, [&](auto done) {
      ws_.async_handshake(response_, "127.0.0.1", target, std::move(done));
    });
    ws_.read_message_max(64 << 20);
  }
  bool connected() const { return !error_; }
  beast::error_code error() const { return error_; }
  const websocket::response_type& handshake_response() const { return response_; }

  beast::error_code SendText(const std::string& text) {
    ws_.text(true);
    return Run(kIoTimeout, [&](auto done) { ws_.async_write(net::buffer(text), std::move(done)); });
  }
  beast::error_code SendJson(const Json& j) { return SendText(j.dump()); }
  beast::error_code SendBinary(const std::string& bytes) {
    ws_.binary(true);
    return Run(kIoTimeout,
               [&](auto done) { ws_.async_write(net::buffer(bytes), std::move(done)); });
  }

  // The next frame, or nullopt on a timeout or a close (last_error() tells which).
  std::optional<Frame> Read(milliseconds timeout = kIoTimeout) {
    buffer_.consume(buffer_.size());
    last_error_ = Run(timeout, [&](auto done) { ws_.async_read(buffer_, std::move(done)); });
    if (last_error_) return std::nullopt;
    return Frame{ws_.got_binary(), beast::buffers_to_string(buffer_.data())};
  }
  // The next text frame, skipping tiles.
  std::optional<Json> ReadJson(milliseconds timeout = kIoTimeout) {
    while (auto frame = Read(timeout)) {
      if (!frame->binary) return frame->json();
    }
    return std::nullopt;
  }
  beast::error_code last_error() const { return last_error_; }
  websocket::close_reason close_reason() const { return ws_.reason(); }

 private:
  template <typename Start>
  beast::error_code Run(milliseconds timeout, Start start) {
    beast::error_code result = beast::error::timeout;
    bool finished = false;
    start([&](beast::error_code ec, auto&&...) {
      result = ec;
      finished = true;
    });
    ioc_.restart();
    ioc_.run_for(timeout);
    if (!finished) {
      beast::get_lowest_layer(ws_).socket().cancel();
      ioc_.restart();
      ioc_.run();
      return beast::error::timeout;
    }
    return result;
  }

  net::io_context ioc_;
  websocket::stream<beast::tcp_stream> ws_;
  websocket::response_type response_;
  beast::flat_buffer buffer_;
  beast::error_code error_, last_error_;
};

}  // namespace planet::server::testing
