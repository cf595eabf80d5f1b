// One HTTP/1.1 connection: reads requests (bounded pipelining), hands them to the Api, writes the
// replies in request order, enforces the limits and timeouts of ServerConfig (internal).
#pragma once

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <chrono>
#include <deque>
#include <memory>
#include <optional>

#include "connection_slots.h"
#include "server_state.h"

namespace planet::server {

namespace beast = boost::beast;

// Bodies from this size are sent from send memory's file with sendfile(2) when they have one;
// smaller ones are copied with their head in one sendmsg, which costs less than two system
// calls (docs/benchmarks.md, "Cached tiles against nginx").
constexpr size_t kFileWriteMinBytes = 16 * 1024;

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  // `refuse`: the server is at max_connections; answer 503 once and close.
  HttpSession(tcp::socket socket, Server::State& state, bool refuse);
  ~HttpSession();

  void Start();
  // Shutdown: close at once if idle, else after the replies in flight.
  void Drain();
  // The listener needs this connection's slot (at max_connections): closed without a reply if it
  // is still waiting on its client for a request, else left alone.
  void Reclaim();

  // Where this connection stands in the listener's waiting lines (Server::State::waiting).
  WaitingConnections<HttpSession>::Membership waiting;

 private:
  struct Slot {
    RequestInfo request;
    std::optional<Reply> reply;
    std::chrono::steady_clock::time_point start;
    bool in_handle = false;  // Api::Handle is running for it (touched on its thread only)
  };

  void DoRead();
  void OnRead(beast::error_code ec);
  void Enqueue(RequestInfo request, std::optional<Reply> immediate);
  // A WebSocket upgrade of a stream target: hands the connection to a StreamSession (or answers
  // 503 when there are too many). False: not a stream target, answered as an HTTP request.
  bool TryUpgrade(http::request<http::empty_body>& request, RequestInfo& info);
  // After a request's headers: reads its body (none but POST heights may have one).
  void OnHeader(beast::error_code ec);
  void ReadBody();
  bool ReadGotSome() const { return body_parser_ ? body_parser_->got_some() : parser_->got_some(); }
  void MaybeWrite();
  void OnWrite(beast::error_code ec, size_t bytes);
  void Close();
  // The deadline for the client's next request. beast::tcp_stream's own timeout cannot serve:
  // it is fixed when a read starts, and a read ahead (pipelining) starts while replies are
  // pending, when the client owes nothing; its expiry would also close the socket under the
  // pending replies. So: no deadline while replies are pending, this one once they are written.
  // While it is armed the connection waits on its client, owed nothing, and is in the listener's
  // line of connections whose slot may be reclaimed (Server::State::waiting). The timeout is the
  // header timeout for a request begun (or a first one), else the idle timeout, both shortened
  // as the connection slots fill (TimeoutUnderPressure).
  void ArmReadDeadline();
  // The deadline of a reply written with sendfile (file_write.h), which beast::tcp_stream's
  // timeout does not cover: the idle timeout, as for other writes; at expiry the socket's
  // operations are cancelled and the connection closes.
  void ArmWriteDeadline();
  void CancelReadDeadline();
  // A request with a body (refused: the API takes none): 405 for a method the API does not
  // serve, else 413; the connection closes after it, unread body and all.
  void RejectBody(const http::request<http::empty_body>& request);
  // A reply for a request that could not be parsed; the connection closes after it.
  void RejectAndClose(http::status status, const char* code, const char* message);

  beast::tcp_stream stream_;             // moved to a StreamSession by TryUpgrade (handed_off_)
  const net::any_io_executor executor_;  // the connection's strand, also after a hand-off
  bool handed_off_ = false;
  net::steady_timer read_deadline_;
  net::steady_timer write_deadline_;
  uint64_t write_deadline_epoch_ = 0;  // one per file write: stale expiries are ignored
  uint64_t read_deadline_epoch_ = 0;   // stale expiries are ignored
  bool read_deadline_armed_ = false;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::empty_body>> parser_;
  // The one request with a body, POST heights (query_routes.h): parser_ moved here after its
  // headers, to read the body.
  std::optional<http::request_parser<http::string_body>> body_parser_;
  std::deque<std::shared_ptr<Slot>> queue_;
  Server::State& state_;
  bool refuse_;
  bool reading_ = false;
  bool writing_ = false;
  bool closing_ = false;  // no more requests are read
  bool first_request_ = true;
};

}  // namespace planet::server
