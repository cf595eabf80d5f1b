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
#include "simple_request.h"

namespace planet::server {

namespace beast = boost::beast;

// Cached bodies from this size are kept with the head a keep-alive HTTP/1.1 GET gets before them
// (CachedTile::reply). Below kFileWriteMinBytes such a hit goes out whole by reference through a
// pipe (file_write.h): one range of pages, nothing copied by the server, laid out for the client
// as a file of that one reply. For glb 6's 23 KB this measured faster than copying head and body,
// for the client most; fpt 6's 4 KB stays copied. From kFileWriteMinBytes the head is copied and
// the body follows by reference from where it lies behind the kept head: for glb 8's 320 KB a few
// per cent faster than the whole reply (docs/benchmarks.md, "The whole reply by reference").
constexpr size_t kWholeReplyMinBytes = 16 * 1024;
// Replies not sent whole (HTTP/1.0, Connection: close, a body not cached, and every body from
// this size) send bodies from this size by reference from send memory's file when they have
// one, their head copied; smaller ones are copied with their head in one sendmsg. A copied body
// lies in TCP's own 32 KiB pages, a few fragments a packet, where one sent by reference is a
// fragment per 4 KiB page of the memfd; behind a separate head, for fpt 8's 54 KB the copy measured
// faster, client and server together (docs/benchmarks.md, "Mid-size bodies copied").
constexpr size_t kFileWriteMinBytes = 64 * 1024;
// The hit path reads up to this much at a time (a tile client's request is a few hundred bytes).
constexpr size_t kReadBytes = 4096;

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  // `waiting_line`: its I/O thread's line in state.waiting. `refuse`: the server is at
  // max_connections; answer 503 once and close.
  HttpSession(tcp::socket socket, Server::State& state,
              WaitingConnections<HttpSession>& waiting_line, bool refuse);
  ~HttpSession();

  void Start();
  // Shutdown: close at once if idle, else after the replies in flight.
  void Drain();
  // The listener took this connection from the waiting lines for its slot (at max_connections):
  // closed without a reply if it is still waiting on its client and its request has not arrived;
  // else it keeps its slot (and the listener's next accept asks one more connection).
  void Reclaim();

  // Where this connection stands in its thread's waiting line (Server::State::waiting).
  using WaitingKind = WaitingConnections<HttpSession>::Kind;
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
  // Whether the request being read has begun: by its parser, or (ReadSome) by the bytes read.
  bool ReadGotSome() const {
    if (body_parser_) return body_parser_->got_some();
    return parser_ ? parser_->got_some() : buffer_.size() > 0;
  }
  // Whether the next request's head is here, read or waiting in the socket (Reclaim).
  bool RequestArrived();
  // The hit path (simple_request.h): reads what the socket has into buffer_, then DoRead again.
  void ReadSome();
  // A simple request for a cached tile, answered and consumed: written at once or left pending
  // (writing_); false when the tile is not in the cache (Beast's path answers it).
  bool AnswerHit(const SimpleRequest& request);
  // What a hit's metrics and log line need; the views valid for the call.
  struct HitLog {
    std::chrono::steady_clock::time_point start;
    bool keep_alive = true;
    std::string_view method, target;
  };
  // Counts and logs a hit's reply, and closes after it when it must.
  void FinishHit(beast::error_code ec, size_t bytes, const HitLog& hit);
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
  // The deadline is kept lazily: one timer runs on from request to request and, when it fires,
  // checks the deadline of now (read_deadline_at_), so a request costs no timer operation.
  void StartReadTimer();
  void OnReadTimer(beast::error_code ec, uint64_t epoch);
  // The client owes nothing now (the timer runs on, idle). StopReadTimer: also the timer.
  void CancelReadDeadline();
  void StopReadTimer();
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
  uint64_t read_deadline_epoch_ = 0;   // of the timer's wait: stale ones are ignored
  bool read_deadline_armed_ = false;   // the client owes a request by read_deadline_at_
  bool read_deadline_begun_ = false;   // ...of which it had sent some bytes (header timeout)
  std::chrono::steady_clock::time_point read_deadline_at_;
  bool read_timer_running_ = false;
  std::chrono::steady_clock::time_point read_timer_expiry_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::empty_body>> parser_;
  // The one request with a body, POST heights (query_routes.h): parser_ moved here after its
  // headers, to read the body.
  std::optional<http::request_parser<http::string_body>> body_parser_;
  std::deque<std::shared_ptr<Slot>> queue_;
  Server::State& state_;
  WaitingConnections<HttpSession>& waiting_line_;
  bool refuse_;
  bool reading_ = false;
  bool writing_ = false;
  bool closing_ = false;  // no more requests are read
  bool first_request_ = true;
  // A hit whose write is pending (AnswerHit): its tile, kept alive until written, and its log.
  struct PendingHit {
    std::chrono::steady_clock::time_point start;
    bool keep_alive = true;
    std::string method, target;  // target: only when request lines are logged
    HitLog log() const { return {start, keep_alive, method, target}; }
  };
  CachedTilePtr hit_tile_;
  PendingHit pending_hit_;
};

}  // namespace planet::server
