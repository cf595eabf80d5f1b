// One HTTP/1.1 connection: reads requests (bounded pipelining), hands them to the Api, writes the
// replies in request order, enforces the limits and timeouts of ServerConfig (internal).
#pragma once

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <chrono>
#include <deque>
#include <memory>
#include <optional>

#include "server_state.h"

namespace planet::server {

namespace beast = boost::beast;

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  // `refuse`: the server is at max_connections; answer 503 once and close.
  HttpSession(tcp::socket socket, Server::State& state, bool refuse);
  ~HttpSession();

  void Start();
  // Shutdown: close at once if idle, else after the replies in flight.
  void Drain();

 private:
  struct Slot {
    RequestInfo request;
    std::optional<Reply> reply;
    std::chrono::steady_clock::time_point start;
  };

  void DoRead();
  void OnRead(beast::error_code ec);
  void Enqueue(RequestInfo request, std::optional<Reply> immediate);
  void MaybeWrite();
  void OnWrite(beast::error_code ec, size_t bytes);
  void Close();
  // A reply for a request that could not be parsed; the connection closes after it.
  void RejectAndClose(http::status status, const char* code, const char* message);

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::empty_body>> parser_;
  std::deque<std::shared_ptr<Slot>> queue_;
  Server::State& state_;
  bool refuse_;
  bool reading_ = false;
  bool writing_ = false;
  bool closing_ = false;  // no more requests are read
  bool first_request_ = true;
};

}  // namespace planet::server
