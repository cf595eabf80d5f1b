// Fuzzes the HTTP session over a real loopback socket: the input is sent to an in-process server
// as request bytes, the client's side is then shut, and every byte that comes back must be
// well-framed replies — each a complete HTTP/1.x response with an explicit length (or none where
// the status has no body), as many as the requests that parsed plus at most one error, nothing
// after the last — and the server must close the connection within the time limit (no hang).
// A switch to WebSocket (101) ends the check.
#include <netinet/in.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <boost/beast/http.hpp>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "planet/server/server.h"

namespace {

namespace http = boost::beast::http;
using planet::server::Server;

Server& TheServer() {
  static std::unique_ptr<Server> server = [] {
    planet::server::ServerConfig config;
    config.address = "127.0.0.1";
    config.port = 0;
    config.io_threads = 1;
    config.workers = 1;
    config.cache_bytes = size_t{16} << 20;
    auto logger =
        std::make_shared<spdlog::logger>("fuzz", std::make_shared<spdlog::sinks::null_sink_mt>());
    auto started = Server::Start(config, logger);
    if (!started.ok()) std::abort();
    return std::move(*started);
  }();
  return *server;
}

[[noreturn]] void Fail(const char* why) {
  std::fprintf(stderr, "http_session_fuzz: %s\n", why);
  std::abort();
}

// Sends `request` on a fresh connection, shuts the sending side, and returns all that came back.
std::string Exchange(std::string_view request) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) Fail("socket");
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(TheServer().port());
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) Fail("connect");
  const timeval timeout{30, 0};  // far beyond any reply; reached only by a hang
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof timeout);
  for (size_t sent = 0; sent < request.size();) {
    const ssize_t n = send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;  // the server closed early (after an error reply): fine
    sent += static_cast<size_t>(n);
  }
  shutdown(fd, SHUT_WR);
  std::string reply;
  char buffer[65536];
  for (;;) {
    const ssize_t n = recv(fd, buffer, sizeof buffer, 0);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) Fail("the server did not close the connection");
      break;  // reset after an error reply: what arrived is still checked
    }
    reply.append(buffer, static_cast<size_t>(n));
  }
  close(fd);
  return reply;
}

// The methods of the requests in `bytes` that parse completely without a body, in order, as the
// server's parser (the same Beast parser and header limit) reads them.
std::vector<http::verb> RequestMethods(std::string_view bytes) {
  std::vector<http::verb> methods;
  while (!bytes.empty()) {
    http::request_parser<http::empty_body> parser;
    parser.header_limit(16384);
    parser.body_limit(0);
    boost::beast::error_code ec;
    size_t used = 0;
    while (!parser.is_done() && !ec) {
      const size_t n =
          parser.put(boost::asio::buffer(bytes.data() + used, bytes.size() - used), ec);
      if (n == 0 && !ec) break;  // needs more bytes than there are
      used += n;
    }
    if (ec || !parser.is_done()) break;
    methods.push_back(parser.get().method());
    bytes.remove_prefix(used);
  }
  return methods;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view request(reinterpret_cast<const char*>(data), size);
  const std::string reply = Exchange(request);
  const std::vector<http::verb> methods = RequestMethods(request);
  std::string_view rest = reply;
  size_t replies = 0;
  while (!rest.empty()) {
    http::response_parser<http::string_body> parser;
    parser.body_limit(std::numeric_limits<uint64_t>::max());
    parser.eager(true);
    parser.skip(replies < methods.size() && methods[replies] == http::verb::head);
    boost::beast::error_code ec;
    size_t used = 0;
    while (!parser.is_done() && !ec) {
      const size_t n = parser.put(boost::asio::buffer(rest.data() + used, rest.size() - used), ec);
      if (n == 0 && !ec) break;
      used += n;
    }
    if (ec || !parser.is_done()) Fail("a truncated or malformed reply");
    const auto& message = parser.get();
    if (message.result() == http::status::switching_protocols) return 0;  // a stream now
    const unsigned status = message.result_int();
    const bool bodiless = status == 204 || status == 304;
    if (!bodiless && !message.has_content_length() && !message.chunked()) {
      Fail("a reply without an explicit length");
    }
    ++replies;
    rest.remove_prefix(used);
  }
  if (replies > methods.size() + 1) Fail("more replies than requests");
  return 0;
}
