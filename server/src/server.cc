#include "planet/server/server.h"

#include <sys/resource.h>

#include <algorithm>
#include <filesystem>

#include "congestion_control.h"
#include "file_write.h"
#include "http_session.h"
#include "send_memory.h"
#include "server_state.h"
#include "splice_pipes.h"
#include "stream_session.h"

namespace planet::server {
namespace {

// How much send memory is pre-touched at start (at most the cache's budget): ~150 ms of one core
// on the project's VM, enough for the first few thousand cold tiles.
constexpr size_t kSendMemoryReserve = size_t{32} << 20;

// Descriptors kept for what is not a connection: the listener, epoll and timers, cache files,
// the log, and the pipes large bodies are sent through (splice_pipes.h).
constexpr size_t kReservedDescriptors = 64 + 2 * kMaxSplicePipes;

// More connection slots: the soft limit on open files raised to the hard one (the usual soft
// limit, 1,024, would stop accepting below the default --max-connections). Returns the limit.
size_t RaiseDescriptorLimit() {
  rlimit limit{};
  if (getrlimit(RLIMIT_NOFILE, &limit) != 0) return 1024;
  if (limit.rlim_cur < limit.rlim_max) {
    rlimit raised = limit;
    raised.rlim_cur = limit.rlim_max;
    if (setrlimit(RLIMIT_NOFILE, &raised) == 0) limit = raised;
  }
  return limit.rlim_cur == RLIM_INFINITY ? SIZE_MAX : static_cast<size_t>(limit.rlim_cur);
}

// Printable ASCII only, at most 200 characters: request targets are untrusted.
std::string Sanitized(std::string_view text) {
  std::string out;
  for (char c : text.substr(0, 200)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  if (text.size() > 200) out += "...";
  return out;
}

std::string JsonEscaped(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

void Accept(Server::State& state);

// Accepts again when `at` comes or a connection ends (Server::State::SlotFreed), the first.
void AcceptLater(Server::State& state, std::chrono::steady_clock::time_point at) {
  state.accept_paused.store(true, std::memory_order_relaxed);
  state.accept_retry_timer.expires_at(at);
  state.accept_retry_timer.async_wait([&state](boost::system::error_code) {
    state.accept_paused.store(false, std::memory_order_relaxed);
    if (state.acceptor.is_open()) Accept(state);
  });
}

// The connection slots held, not counting those already asked to give theirs up.
size_t SlotsHeld(const Server::State& state) {
  const size_t connections = state.connections.load(std::memory_order_relaxed);
  const size_t taken = state.waiting.taken();
  return connections > taken ? connections - taken : 0;
}

void Accept(Server::State& state) {
  // At the limit, with no waiting connection old enough to give up its slot (connection_slots.h),
  // the next connection stays in the listen backlog until one is, or a slot frees.
  if (SlotsHeld(state) >= state.connection_slots) {
    const auto now = std::chrono::steady_clock::now();
    if (const auto first = state.waiting.NextSince(); first && *first + kReclaimGrace > now) {
      AcceptLater(state, *first + kReclaimGrace);
      return;
    }
  }
  const size_t thread = state.NextThread();
  state.acceptor.async_accept(
      net::make_strand(state.Context(thread)),
      [&state, thread](boost::system::error_code ec, tcp::socket socket) {
        if (ec == net::error::operation_aborted || !state.acceptor.is_open()) return;
        if (ec) {
          // Out of file descriptors, typically: the connection stays in the backlog and an
          // accept now would fail at once, again and again. Wait a little instead of spinning.
          AcceptLater(state, std::chrono::steady_clock::now() + std::chrono::milliseconds(100));
          return;
        }
        // Replies and stream frames go out at once: with Nagle's algorithm a small frame after
        // a large one waits for the client's delayed ACK (~40 ms on Linux).
        boost::system::error_code ignored;
        socket.set_option(tcp::no_delay(true), ignored);
        // At the limit, the slot of the connection that has waited longest on its client for a
        // request (new ones first, kept-alive ones last), at least kReclaimGrace, is asked for
        // this one — and more, while the slots are exceeded (one asked kept its slot). Only when
        // every connection is busy with a request is the new one refused (503); when those that
        // wait are all newer (they became so since Accept looked), the slots are exceeded by one
        // until the next accept.
        bool refuse = false;
        const auto waited_since = std::chrono::steady_clock::now() - kReclaimGrace;
        for (bool first = true; SlotsHeld(state) >= state.connection_slots; first = false) {
          auto waiting = state.waiting.TakeOldest(waited_since);
          if (!waiting) {
            refuse = first && state.waiting.size() == 0;
            break;
          }
          waiting->Reclaim();
        }
        auto session = std::make_shared<HttpSession>(std::move(socket), state,
                                                     state.waiting.line(thread), refuse);
        state.Register(session);
        session->Start();
        Accept(state);
      });
}

}  // namespace

void Server::State::Register(const std::shared_ptr<HttpSession>& session) {
  std::lock_guard lock(sessions_mutex);
  sessions.insert(session);
}

void Server::State::RegisterStream(const std::shared_ptr<StreamSession>& stream) {
  std::lock_guard lock(sessions_mutex);
  streams.insert(stream);
}

void Server::State::UnregisterStreams() {
  std::lock_guard lock(sessions_mutex);
  for (auto it = streams.begin(); it != streams.end();) {
    it = it->expired() ? streams.erase(it) : std::next(it);
  }
}

void Server::State::Unregister(const HttpSession*) {
  // Expired entries are swept here; the session itself is already being destroyed.
  std::lock_guard lock(sessions_mutex);
  for (auto it = sessions.begin(); it != sessions.end();) {
    it = it->expired() ? sessions.erase(it) : std::next(it);
  }
}

void Server::State::LogRequest(const RequestInfo& request, const Reply& reply, size_t bytes,
                               int64_t microseconds) const {
  LogLine(request.method_text, request.target, reply.message.result_int(), bytes, microseconds,
          reply.route, reply.cache, reply.generation_micros);
}

void Server::State::LogLine(std::string_view method, std::string_view target, unsigned status,
                            size_t bytes, int64_t microseconds, const char* route,
                            const char* cache, int64_t generation_micros) const {
  // Checked first: the arguments below cost allocations, and --log-level warn skips the line.
  if (!LogsRequests()) return;
  // A tile generated for the request also tells how long the generation took ("gen").
  const bool generated = generation_micros >= 0;
  if (log_format == LogFormat::kJson) {
    logger->info(
        "{{\"method\":\"{}\",\"target\":\"{}\",\"status\":{},\"bytes\":{},\"us\":{},"
        "\"route\":\"{}\",\"cache\":\"{}\"{}{}}}",
        JsonEscaped(Sanitized(method)), JsonEscaped(Sanitized(target)), status, bytes, microseconds,
        route, cache, generated ? ",\"gen_us\":" : "",
        generated ? std::to_string(generation_micros) : std::string());
  } else {
    logger->info("{} {} {} {}B {}us {} cache={}{}{}", Sanitized(method), Sanitized(target), status,
                 bytes, microseconds, route, cache, generated ? " gen=" : "",
                 generated ? std::to_string(generation_micros) + "us" : std::string());
  }
}

Server::State::State(const ServerConfig& c, std::shared_ptr<spdlog::logger> l, LogFormat f)
    : config(c),
      logger(std::move(l)),
      log_format(f),
      waiting(static_cast<size_t>(std::max(c.io_threads, 1))),
      ioc(1),
      control(net::make_strand(ioc)),
      acceptor(control),
      drain_timer(control),
      accept_retry_timer(control),
      tiles(TileService::Options{c.cache_bytes, c.workers, c.max_queued_generations,
                                 RenderTileHeaderLines, ReplyHead(c, kWholeReplyMinBytes)}),
      api(config, tiles, metrics) {}

Server::Server(std::unique_ptr<State> state) : state_(std::move(state)) {}

Server::~Server() {
  Shutdown();
  Wait();
}

generator::StatusOr<std::unique_ptr<Server>> Server::Start(const ServerConfig& config,
                                                           std::shared_ptr<spdlog::logger> logger,
                                                           LogFormat log_format) {
  if (config.io_threads < 1 || config.workers < 1) {
    return Status::InvalidArgument("threads and workers must be at least 1");
  }
  if (!config.web_root.empty()) {
    std::error_code error;
    if (!std::filesystem::is_directory(config.web_root, error)) {
      return Status::InvalidArgument("the web root is not a directory");
    }
  }
  boost::system::error_code ec;
  const net::ip::address address = net::ip::make_address(config.address, ec);
  if (ec) return Status::InvalidArgument("not an IP address: " + config.address.substr(0, 64));

  auto state = std::make_unique<State>(config, std::move(logger), log_format);
  const size_t descriptors = RaiseDescriptorLimit();
  state->connection_slots = config.max_connections;
  if (descriptors < kReservedDescriptors + config.max_connections) {
    state->connection_slots = descriptors > 2 * kReservedDescriptors
                                  ? descriptors - kReservedDescriptors
                                  : descriptors / 2;
    state->logger->warn(
        "max_connections {} is more than the open-file limit {} allows; serving at most {}",
        config.max_connections, descriptors, state->connection_slots);
  }
  const tcp::endpoint endpoint(address, config.port);
  const auto cannot_listen = [&] {
    return Status::InvalidArgument("cannot listen on " + config.address + ":" +
                                   std::to_string(config.port) + ": " + ec.message());
  };
  state->acceptor.open(endpoint.protocol(), ec);
  if (!ec) state->acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) state->acceptor.bind(endpoint, ec);
  if (ec) return cannot_listen();
  // Before listen: connections take it from the listener (congestion_control.h).
  if (Status chosen = ApplyCongestionControl(state->acceptor.native_handle(),
                                             config.congestion_control, address.is_loopback());
      !chosen.ok()) {
    return chosen;
  }
  state->acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) return cannot_listen();
  state->port = state->acceptor.local_endpoint().port();
  state->congestion_control = CongestionControlOf(state->acceptor.native_handle());
  // Send memory the kernel has touched, for the first tiles' bodies (send_memory.h). Before the
  // first request, so that it never competes with one; the pool is the process's, so only the
  // first server of a process pays.
  const size_t reserve = std::min(config.cache_bytes, kSendMemoryReserve);
  SendMemory::Global().Reserve(reserve);
  // And then a region kept ready in the background, until the pool holds as much as the cache
  // can use (then evicted tiles' blocks are recycled).
  if (reserve > 0) {
    SendMemory::Global().KeepReady(SendMemory::kRegionBytes, config.cache_bytes + reserve);
  }
  Accept(*state);
  for (int i = 1; i < config.io_threads; ++i) {
    state->more_contexts.push_back(std::make_unique<net::io_context>(1));
    state->more_guards.push_back(net::make_work_guard(*state->more_contexts.back()));
  }
  state->threads.emplace_back([s = state.get()] {
    BlockBrokenPipeSignal();  // file writes (file_write.h)
    s->ioc.run();
    // The listener is closed and every connection gone (or the drain timed out): the other
    // threads end when their contexts have nothing left to do.
    for (auto& guard : s->more_guards) guard.reset();
  });
  for (auto& context : state->more_contexts) {
    state->threads.emplace_back([c = context.get()] {
      BlockBrokenPipeSignal();
      c->run();
    });
  }
  return std::unique_ptr<Server>(new Server(std::move(state)));
}

uint16_t Server::port() const { return state_->port; }
const std::string& Server::congestion_control() const { return state_->congestion_control; }

std::string Server::url() const {
  const std::string host = state_->config.address.find(':') != std::string::npos
                               ? "[" + state_->config.address + "]"
                               : state_->config.address;
  return "http://" + host + ":" + std::to_string(state_->port) + "/";
}

void Server::Shutdown() {
  if (state_->draining.exchange(true)) return;
  net::post(state_->control, [s = state_.get()] {
    boost::system::error_code ignored;
    s->acceptor.close(ignored);
    s->accept_retry_timer.cancel();
    std::vector<std::shared_ptr<HttpSession>> live;
    {
      std::lock_guard lock(s->sessions_mutex);
      for (const auto& weak : s->sessions)
        if (auto session = weak.lock()) live.push_back(std::move(session));
    }
    for (const auto& session : live) session->Drain();
    std::vector<std::shared_ptr<StreamSession>> live_streams;
    {
      std::lock_guard lock(s->sessions_mutex);
      for (const auto& weak : s->streams)
        if (auto stream = weak.lock()) live_streams.push_back(std::move(stream));
    }
    for (const auto& stream : live_streams) stream->Drain();
    // Whatever is still running after the drain timeout is cut off.
    s->drain_timer.expires_after(s->config.drain_timeout);
    s->drain_timer.async_wait([s](boost::system::error_code ec) {
      if (!ec) s->StopAll();
    });
  });
}

void Server::Wait() {
  std::call_once(state_->wait_once, [this] {
    // The drain timer keeps the I/O threads alive until it fires or is cancelled; cancel it
    // when the last connection is gone by polling the count (cheap, and only at shutdown).
    std::thread watcher([s = state_.get()] {
      while (!s->ioc.stopped()) {
        if (s->draining.load() && s->connections.load() == 0) {
          net::post(s->control, [s] { s->drain_timer.cancel(); });
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    });
    for (std::thread& t : state_->threads) t.join();
    watcher.join();
  });
}

TileService& Server::tiles() { return state_->tiles; }
Metrics& Server::metrics() { return state_->metrics; }

}  // namespace planet::server
