#include "http_session.h"

#include <array>
#include <boost/beast/websocket.hpp>
#include <cassert>
#include <string_view>
#include <thread>

#include "file_write.h"
#include "http_util.h"
#include "query_routes.h"
#include "simple_request.h"
#include "splice_pipes.h"
#include "stream_session.h"

namespace planet::server {
namespace {

constexpr const char* kHeadersTooLarge = "the request line and headers are too large";

// A file is passed for whole replies from kWholeReplyMinBytes (below kFileWriteMinBytes) and for
// bodies from kFileWriteMinBytes, and WriteHeadAndBody sends one through a pipe from
// kSpliceMinBytes: so every reply sent by reference goes through a pipe (sendfile only when none
// can be had).
static_assert(kWholeReplyMinBytes >= kSpliceMinBytes);
static_assert(kFileWriteMinBytes >= kSpliceMinBytes);

// Whether a request's headers are those of POST heights, the one request with a body.
bool TakesBody(const http::request<http::empty_body>& header) {
  const beast::string_view target = header.target();
  return TakesQueryBody(header.method(), std::string_view(target.data(), target.size()));
}

}  // namespace

HttpSession::HttpSession(tcp::socket socket, Server::State& state,
                         WaitingConnections<HttpSession>& waiting_line, bool refuse)
    : stream_(std::move(socket)),
      executor_(stream_.get_executor()),
      read_deadline_(executor_),
      write_deadline_(executor_),
      state_(state),
      waiting_line_(waiting_line),
      refuse_(refuse) {
  state_.connections.fetch_add(1, std::memory_order_relaxed);
  state_.metrics.ConnectionOpened();
}

HttpSession::~HttpSession() {
  waiting_line_.End(waiting);
  state_.metrics.ConnectionEnded();
  state_.connections.fetch_sub(1, std::memory_order_relaxed);
  state_.SlotFreed();
  state_.Unregister(this);
}

void HttpSession::Start() {
  // From its accept the connection waits on its client for a request, so its slot may go to a
  // newer one from then on (it is asked on its strand, after this start).
  if (!refuse_) {
    waiting_line_.Join(waiting, weak_from_this(), WaitingKind::kNew,
                       std::chrono::steady_clock::now());
  }
  net::dispatch(executor_, [self = shared_from_this()] {
    if (self->refuse_) {
      self->RejectAndClose(http::status::service_unavailable, "unavailable",
                           "too many connections; retry shortly");
      return;
    }
    self->DoRead();
  });
}

void HttpSession::Drain() {
  net::dispatch(executor_, [self = shared_from_this()] {
    self->closing_ = true;
    if (self->queue_.empty() && !self->writing_) self->Close();
  });
}

void HttpSession::Reclaim() {
  net::dispatch(executor_, [self = shared_from_this()] {
    if (self->closing_) return;  // its slot is on its way back anyway
    // Its request may have arrived meanwhile, read or not: then it keeps its slot (and the next
    // accept takes one more from those waiting, connection_slots.h).
    if (!self->read_deadline_armed_ || self->RequestArrived()) {
      self->waiting_line_.Keep(self->waiting);
      return;
    }
    self->state_.metrics.ConnectionClosed(Metrics::Closed::kReclaimed);
    self->closing_ = true;
    self->Close();
  });
}

bool HttpSession::RequestArrived() {
  if (parser_ && parser_->is_header_done()) return true;  // Beast has it; OnHeader is on its way
  const std::string_view buffered(static_cast<const char*>(buffer_.data().data()), buffer_.size());
  return RequestHeadArrived(stream_.socket().native_handle(), buffered,
                            state_.config.max_header_bytes);
}

void HttpSession::DoRead() {
  if (reading_ || closing_ || queue_.size() >= state_.config.max_pipeline) return;
  if (state_.draining.load()) {
    closing_ = true;
    if (queue_.empty() && !writing_) Close();
    return;
  }
  // The hit path: whole simple requests already read are answered from the cache while nothing
  // else is owed; a simple request not yet whole is read on.
  for (;;) {
    SimpleRequest simple;
    const std::string_view bytes(static_cast<const char*>(buffer_.data().data()), buffer_.size());
    const SimpleParse parsed = ParseSimpleRequest(bytes, state_.config.max_header_bytes,
                                                  state_.config.max_target_bytes, simple);
    if (parsed == SimpleParse::kIncomplete) {
      ReadSome();
      return;
    }
    if (parsed == SimpleParse::kTooLarge) {
      reading_ = false;
      CancelReadDeadline();
      RejectAndClose(http::status::request_header_fields_too_large, "headers_too_large",
                     kHeadersTooLarge);
      return;
    }
    if (parsed != SimpleParse::kComplete || !queue_.empty() || writing_ || !AnswerHit(simple)) {
      break;
    }
    if (writing_ || closing_) return;  // the pending write's handler goes on
  }
  // Everything else: Beast's parser, from the bytes already read.
  body_parser_.reset();
  parser_.emplace();
  parser_->header_limit(static_cast<uint32_t>(state_.config.max_header_bytes));
  // Beast checks a Content-Length against the limit with the headers, before OnHeader knows the
  // target: so the limit is POST heights' (the only body allowed), and OnHeader refuses the rest.
  parser_->body_limit(kMaxHeightsBodyBytes);
  stream_.expires_never();  // reads have their own deadline (ArmReadDeadline)
  reading_ = true;
  // (Armed already when the request's first bytes came by ReadSome.)
  if (queue_.empty() && !read_deadline_armed_) ArmReadDeadline();
  http::async_read_header(
      stream_, buffer_, *parser_,
      [self = shared_from_this()](beast::error_code ec, size_t) { self->OnHeader(ec); });
}

void HttpSession::ReadSome() {
  // No parser: ReadGotSome looks at the bytes read.
  parser_.reset();
  body_parser_.reset();
  reading_ = true;
  // One deadline for the whole request, however many reads it takes.
  if (queue_.empty() && !read_deadline_armed_) ArmReadDeadline();
  stream_.socket().async_read_some(buffer_.prepare(kReadBytes),
                                   [self = shared_from_this()](beast::error_code ec, size_t n) {
                                     self->reading_ = false;
                                     self->buffer_.commit(n);
                                     if (ec) {
                                       self->OnRead(ec);  // the same ends as a parser's read
                                       return;
                                     }
                                     self->DoRead();
                                   });
}

bool HttpSession::AnswerHit(const SimpleRequest& request) {
  Api::CachedTileHit hit = state_.api.FindCachedTile(request.target, request.accept_encoding);
  if (!hit.tile) return false;
  CancelReadDeadline();
  first_request_ = false;
  const auto start = std::chrono::steady_clock::now();
  state_.metrics.RequestStarted();
  const bool keep_alive = request.keep_alive && !state_.draining.load();
  const std::string_view body =
      request.head ? std::string_view() : std::string_view(hit.tile->bytes);
  auto head = PrerenderedHead(request.version == 10, keep_alive, hit.common_headers,
                              hit.tile->header_lines);
  std::string_view sent = body;
  auto file = body.size() >= kFileWriteMinBytes ? hit.tile->file : std::nullopt;
  if (hit.tile->reply_file() && !request.head && body.size() < kFileWriteMinBytes && keep_alive &&
      request.version != 10) {
    // The head kept before the body is this one (ReplyHead): the whole reply goes from its pages.
    assert(hit.tile->reply.substr(0, hit.tile->reply.size() - body.size()) ==
           KeepAliveHead(hit.common_headers, hit.tile->header_lines));
    head = {};
    sent = hit.tile->reply;
    file = hit.tile->reply_file();
  }
  size_t written = 0;
  beast::error_code ec;
  const WriteStart write =
      WriteHeadAndBody(stream_.socket(), executor_, head, sent, file, written, ec,
                       [self = shared_from_this()](beast::error_code e, size_t bytes) {
                         ++self->write_deadline_epoch_;  // an expiry already queued is stale
                         self->write_deadline_.cancel();
                         self->writing_ = false;
                         const CachedTilePtr tile = std::move(self->hit_tile_);  // kept until here
                         self->FinishHit(e, bytes, self->pending_hit_.log());
                         if (!self->closing_) self->DoRead();
                       });
  const std::string_view method = request.head ? "HEAD" : "GET";
  if (write == WriteStart::kPending) {
    writing_ = true;
    hit_tile_ = std::move(hit.tile);
    pending_hit_ = PendingHit{start, keep_alive, std::string(method),
                              state_.LogsRequests() ? std::string(request.target) : std::string()};
    ArmWriteDeadline();
    buffer_.consume(request.size);
    return true;
  }
  FinishHit(ec, written, {start, keep_alive, method, request.target});
  buffer_.consume(request.size);
  return true;
}

void HttpSession::FinishHit(beast::error_code ec, size_t bytes, const HitLog& hit) {
  const int64_t micros = MicrosecondsSince(hit.start);
  const double seconds = static_cast<double>(micros) * 1e-6;
  if (ec) {
    state_.metrics.RequestFinished(RouteName(Route::kTile), 499, seconds);  // as OnWrite counts
  } else {
    state_.metrics.TileHitFinished(seconds);
  }
  state_.LogLine(hit.method, hit.target, 200, bytes, micros, RouteName(Route::kTile), "hit", -1);
  if (ec || !hit.keep_alive || closing_) {
    closing_ = true;
    if (!reading_) Close();
  }
}

void HttpSession::OnHeader(beast::error_code ec) {
  if (ec) {
    OnRead(ec);
    return;
  }
  // RFC 9112 framing first: it may rewrite an absolute-form target, which decides the body.
  if (const char* error = RequestFramingError(parser_->get())) {
    reading_ = false;
    CancelReadDeadline();
    RejectAndClose(http::status::bad_request, "bad_request", error);
    return;
  }
  if (!TakesBody(parser_->get())) {
    // An empty chunked body is still a body.
    if (parser_->content_length().value_or(0) > 0 || parser_->chunked()) {
      reading_ = false;
      CancelReadDeadline();
      RejectBody(parser_->get());  // 405 with Allow for other methods, 413 for GET and HEAD
      return;
    }
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code e, size_t) { self->OnRead(e); });
    return;
  }
  body_parser_.emplace(std::move(*parser_));
  body_parser_->body_limit(kMaxHeightsBodyBytes);
  if (beast::iequals(body_parser_->get()[http::field::expect], "100-continue") && !writing_) {
    // curl and others wait for this before sending a larger body. Nothing else is being written
    // (writing_ holds replies back until it is sent).
    static constexpr std::string_view kContinue = "HTTP/1.1 100 Continue\r\n\r\n";
    writing_ = true;
    net::async_write(stream_, net::buffer(kContinue.data(), kContinue.size()),
                     [self = shared_from_this()](beast::error_code e, size_t) {
                       self->writing_ = false;
                       if (e) {
                         self->OnRead(e);
                         return;
                       }
                       self->ReadBody();
                       self->MaybeWrite();
                     });
    return;
  }
  ReadBody();
}

void HttpSession::ReadBody() {
  http::async_read(stream_, buffer_, *body_parser_,
                   [self = shared_from_this()](beast::error_code ec, size_t) { self->OnRead(ec); });
}

void HttpSession::OnRead(beast::error_code ec) {
  reading_ = false;
  CancelReadDeadline();
  if (ec == http::error::partial_message ||
      ((ec == net::error::connection_reset || ec == net::error::eof) && ReadGotSome())) {
    // The client left half-way through a request: there is no one to answer.
    state_.metrics.ConnectionClosed(Metrics::Closed::kAbandoned);
    closing_ = true;
    if (queue_.empty() && !writing_) Close();
    return;
  }
  if (ec == http::error::end_of_stream || ec == net::error::operation_aborted ||
      ec == beast::error::timeout || ec == net::error::connection_reset || ec == net::error::eof) {
    // The client is done, too slow or gone: finish what was asked, then close.
    closing_ = true;
    if (queue_.empty() && !writing_) Close();
    return;
  }
  if (ec == http::error::header_limit) {
    RejectAndClose(http::status::request_header_fields_too_large, "headers_too_large",
                   kHeadersTooLarge);
    return;
  }
  if (ec == http::error::body_limit && (body_parser_ || TakesBody(parser_->get()))) {
    RejectAndClose(http::status::payload_too_large, "payload_too_large",
                   "the body is larger than 1 MiB (1048576 bytes)");
    return;
  }
  if (ec == http::error::body_limit) {
    RejectBody(parser_->get());  // the request line and headers are read
    return;
  }
  if (ec) {
    RejectAndClose(http::status::bad_request, "bad_request", "malformed HTTP request");
    return;
  }
  first_request_ = false;
  const bool with_body = body_parser_.has_value();
  http::request<http::empty_body> request;
  RequestInfo info;
  if (with_body) {
    http::request<http::string_body> full = body_parser_->release();
    info = DescribeRequest(full);
    request = http::request<http::empty_body>(full.base());
  } else {
    request = parser_->release();
    info = DescribeRequest(request);
  }
  if (websocket::is_upgrade(request) && queue_.empty() && !writing_ && TryUpgrade(request, info)) {
    return;  // the connection is the stream's now
  }
  const bool keep_alive = info.keep_alive;
  if (info.target.size() > state_.config.max_target_bytes) {
    info.keep_alive = false;
    Reply reply = state_.api.ErrorReply(info, http::status::uri_too_long, "uri_too_long",
                                        "the request target is too long");
    Enqueue(std::move(info), std::move(reply));
  } else {
    Enqueue(std::move(info), std::nullopt);
  }
  if (!keep_alive) closing_ = true;
  DoRead();
}

bool HttpSession::TryUpgrade(http::request<http::empty_body>& request, RequestInfo& info) {
  auto parsed = ParseTarget(info.target);
  if (!parsed.ok() || parsed->route != Route::kStream) return false;  // answered as HTTP
  if (state_.draining.load() ||
      state_.metrics.open_streams() >= static_cast<int64_t>(state_.config.max_streams)) {
    info.keep_alive = false;
    closing_ = true;
    Reply reply = state_.api.ErrorReply(info, http::status::service_unavailable, "unavailable",
                                        "too many streams; retry shortly");
    reply.route = "stream";
    Enqueue(std::move(info), std::move(reply));
    return true;
  }
  StopReadTimer();  // its handler would hold this session, and its count, alive
  closing_ = true;
  handed_off_ = true;
  auto stream =
      std::make_shared<StreamSession>(std::move(stream_), state_, parsed->planet, std::move(info));
  state_.RegisterStream(stream);
  stream->Start(std::move(request));
  return true;
}

void HttpSession::Enqueue(RequestInfo request, std::optional<Reply> immediate) {
  auto slot = std::make_shared<Slot>();
  slot->start = std::chrono::steady_clock::now();
  slot->request = std::move(request);
  queue_.push_back(slot);
  state_.metrics.RequestStarted();
  if (immediate) {
    slot->reply = std::move(immediate);
    MaybeWrite();
    return;
  }
  // A reply given during Handle, on this thread (a cache hit, an error), is taken as it is; one
  // from a worker thread (a generated tile) is posted back onto this connection's strand.
  const std::thread::id handler_thread = std::this_thread::get_id();
  slot->in_handle = true;
  state_.api.Handle(slot->request, [self = shared_from_this(), slot, handler_thread](Reply reply) {
    if (std::this_thread::get_id() == handler_thread && slot->in_handle) {
      slot->reply = std::move(reply);
      return;
    }
    net::post(self->executor_, [self, slot, reply = std::move(reply)]() mutable {
      slot->reply = std::move(reply);
      self->MaybeWrite();
    });
  });
  slot->in_handle = false;
  MaybeWrite();
}

void HttpSession::MaybeWrite() {
  if (writing_ || queue_.empty() || !queue_.front()->reply) return;
  Reply& reply = *queue_.front()->reply;
  if (state_.draining.load() || (closing_ && queue_.size() == 1)) reply.message.keep_alive(false);
  writing_ = true;
  stream_.expires_after(state_.config.idle_timeout);
  auto on_write = [self = shared_from_this()](beast::error_code ec, size_t bytes) {
    self->OnWrite(ec, bytes);
  };
  if (reply.prerendered) {
    const Reply::Prerendered& p = *reply.prerendered;
    const auto head = PrerenderedHead(reply.message.version() == 10, reply.message.keep_alive(),
                                      p.common_headers, p.headers);
    if (p.body_file && p.body.size() >= kFileWriteMinBytes) {
      ArmWriteDeadline();
      AsyncWriteHeadAndBody(stream_.socket(), executor_, head, p.body, p.body_file,
                            [self = shared_from_this()](beast::error_code ec, size_t bytes) {
                              ++self->write_deadline_epoch_;  // an expiry already queued is stale
                              self->write_deadline_.cancel();
                              self->OnWrite(ec, bytes);
                            });
      return;
    }
    const std::array<net::const_buffer, 5> buffers = {head[0], head[1], head[2], head[3],
                                                      net::buffer(p.body.data(), p.body.size())};
    net::async_write(stream_, buffers, std::move(on_write));
  } else {
    http::async_write(stream_, reply.message, std::move(on_write));
  }
}

void HttpSession::OnWrite(beast::error_code ec, size_t bytes) {
  writing_ = false;
  const std::shared_ptr<Slot> slot = queue_.front();
  queue_.pop_front();
  const Reply& reply = *slot->reply;
  const int64_t micros = MicrosecondsSince(slot->start);
  // 499 (as nginx counts it): the client was gone before its reply was written.
  state_.metrics.RequestFinished(reply.route, ec ? 499 : reply.message.result_int(),
                                 static_cast<double>(micros) * 1e-6);
  state_.LogRequest(slot->request, reply, bytes, micros);
  if (ec || !reply.message.keep_alive()) {
    closing_ = true;
    // Replies still queued were asked for on a connection that is closing: they are dropped.
    for (size_t i = 0; i < queue_.size(); ++i) {
      state_.metrics.RequestFinished("dropped", 499, 0);
    }
    queue_.clear();
    Close();
    return;
  }
  MaybeWrite();
  DoRead();
  if (closing_ && queue_.empty() && !writing_ && !reading_) {
    Close();
  } else if (reading_ && queue_.empty() && !read_deadline_armed_) {
    ArmReadDeadline();  // everything asked for is answered; the read ahead waits on the client
  }
}

void HttpSession::ArmWriteDeadline() {
  write_deadline_.expires_after(state_.config.idle_timeout);
  write_deadline_.async_wait(
      [self = shared_from_this(), epoch = write_deadline_epoch_](beast::error_code ec) {
        // Cancelled, or expired as the write completed: the write is done.
        if (ec || epoch != self->write_deadline_epoch_) return;
        beast::error_code ignored;
        self->stream_.socket().cancel(ignored);  // the write's wait ends with operation_aborted
      });
}

void HttpSession::ArmReadDeadline() {
  const bool request_begun = first_request_ || ReadGotSome();
  const auto timeout = TimeoutUnderPressure(
      request_begun ? state_.config.header_timeout : state_.config.idle_timeout,
      state_.connections.load(std::memory_order_relaxed), state_.connection_slots);
  read_deadline_armed_ = true;
  read_deadline_begun_ = request_begun;
  const auto now = std::chrono::steady_clock::now();
  read_deadline_at_ = now + timeout;
  // The timer runs on from request to request: restarted only when it is not running or would
  // fire after this deadline (OnReadTimer waits on when it fires early).
  if (!read_timer_running_ || read_timer_expiry_ > read_deadline_at_) StartReadTimer();
  waiting_line_.Join(waiting, weak_from_this(),
                     first_request_ ? WaitingKind::kNew : WaitingKind::kKeptAlive, now);
}

void HttpSession::StartReadTimer() {
  const uint64_t epoch = ++read_deadline_epoch_;  // a wait it replaces is stale
  read_timer_running_ = true;
  read_timer_expiry_ = read_deadline_at_;
  read_deadline_.expires_at(read_deadline_at_);
  read_deadline_.async_wait(
      [self = shared_from_this(), epoch](beast::error_code ec) { self->OnReadTimer(ec, epoch); });
}

void HttpSession::OnReadTimer(beast::error_code ec, uint64_t epoch) {
  if (epoch != read_deadline_epoch_) return;  // replaced, or stopped (StopReadTimer)
  read_timer_running_ = false;
  if (ec || !read_deadline_armed_) return;  // nothing is awaited now
  if (std::chrono::steady_clock::now() < read_deadline_at_) {
    StartReadTimer();  // the deadline moved on since the timer started
    return;
  }
  read_deadline_armed_ = false;
  waiting_line_.Leave(waiting);
  if (!reading_ || !queue_.empty()) return;
  // Too slow to send a request, or idle too long: dropped without an answer.
  state_.metrics.ConnectionClosed(read_deadline_begun_ ? Metrics::Closed::kHeaderTimeout
                                                       : Metrics::Closed::kIdleTimeout);
  closing_ = true;
  Close();
}

void HttpSession::CancelReadDeadline() {
  if (read_deadline_armed_) waiting_line_.Leave(waiting);
  read_deadline_armed_ = false;  // the timer, if running, finds nothing to do
}

void HttpSession::StopReadTimer() {
  CancelReadDeadline();
  ++read_deadline_epoch_;
  read_timer_running_ = false;
  read_deadline_.cancel();  // its handler holds the session
}

void HttpSession::RejectAndClose(http::status status, const char* code, const char* message) {
  closing_ = true;
  RequestInfo info;
  info.method_text.assign(1, '-');  // (not = "-": GCC 12's -Wrestrict false positive)
  info.target.assign(1, '-');
  info.keep_alive = false;
  Reply reply = state_.api.ErrorReply(info, status, code, message);
  Enqueue(std::move(info), std::move(reply));
}

void HttpSession::RejectBody(const http::request<http::empty_body>& request) {
  closing_ = true;  // the body is not read: nothing after it can be
  RequestInfo info = DescribeRequest(request);
  info.keep_alive = false;
  const http::verb method = request.method();
  if (method != http::verb::get && method != http::verb::head && method != http::verb::options) {
    Enqueue(std::move(info), std::nullopt);  // the Api's 405, with Allow
    return;
  }
  Reply reply = state_.api.ErrorReply(info, http::status::payload_too_large, "body_not_allowed",
                                      "requests must not have a body");
  Enqueue(std::move(info), std::move(reply));
}

void HttpSession::Close() {
  StopReadTimer();

  if (handed_off_) return;  // the socket is the stream's
  beast::error_code ignored;
  stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
  stream_.close();
}

}  // namespace planet::server
