// What the listener and every session share (internal).
#pragma once

#include <spdlog/spdlog.h>

#include <atomic>
#include <boost/asio.hpp>
#include <chrono>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "api.h"
#include "connection_slots.h"
#include "metrics.h"
#include "planet/server/config.h"
#include "planet/server/server.h"
#include "reply_headers.h"
#include "tile_service.h"

namespace planet::server {

namespace net = boost::asio;
using tcp = net::ip::tcp;

class HttpSession;
class StreamSession;

// For the request log and the latency histogram.
inline int64_t MicrosecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() -
                                                               start)
      .count();
}

struct Server::State {
  State(const ServerConfig& c, std::shared_ptr<spdlog::logger> l, LogFormat f);  // server.cc

  void Register(const std::shared_ptr<HttpSession>& session);
  void Unregister(const HttpSession* session);
  // Streams (proto/STREAM.md), drained at shutdown.
  void RegisterStream(const std::shared_ptr<StreamSession>& stream);
  void UnregisterStreams();
  // A connection ended: if the listener stopped accepting at the limit (server.cc), it goes on.
  // Not once draining: the listener is closed, and `control` may be gone before the handlers
  // that hold the last sessions are destroyed.
  void SlotFreed() {
    if (accept_paused.load(std::memory_order_relaxed) && !draining.load()) {
      net::post(control, [this] { accept_retry_timer.cancel(); });
    }
  }
  // Logs one request line.
  void LogRequest(const RequestInfo& request, const Reply& reply, size_t bytes,
                  int64_t microseconds) const;
  // The same line from its parts (the hit path has no RequestInfo); generation_micros < 0: none.
  void LogLine(std::string_view method, std::string_view target, unsigned status, size_t bytes,
               int64_t microseconds, const char* route, const char* cache,
               int64_t generation_micros) const;
  // Whether request lines are logged (the level is info or finer): else skip building them.
  bool LogsRequests() const { return logger->should_log(spdlog::level::info); }

  // Declaration order is destruction order reversed, and it matters: the generation pool (in
  // `tiles`) is joined first, while its tasks can still post to the io_context; the io_context
  // then destroys the handlers that still hold sessions, which touch the members above it.
  const ServerConfig config;
  const std::shared_ptr<spdlog::logger> logger;
  const LogFormat log_format;
  Metrics metrics;
  std::atomic<bool> draining{false};
  std::atomic<size_t> connections{0};
  // max_connections, or fewer if the process's descriptor limit cannot hold that many (Start).
  size_t connection_slots = 0;
  // Connections waiting on their client, owed nothing: at the limit the oldest gives up its slot.
  // A line per I/O thread (index as NextThread's), each connection in its thread's.
  WaitingLines<HttpSession> waiting;
  std::mutex sessions_mutex;
  std::set<std::weak_ptr<HttpSession>, std::owner_less<std::weak_ptr<HttpSession>>> sessions;
  std::set<std::weak_ptr<StreamSession>, std::owner_less<std::weak_ptr<StreamSession>>> streams;
  std::once_flag wait_once;
  uint16_t port = 0;
  std::string congestion_control;  // the listener's, read back after listen (Start)
  std::vector<std::thread> threads;

  // One io_context per I/O thread, each connection on one of them for its whole life (as nginx's
  // workers have theirs): a connection's handlers never wake another thread, and no thread
  // contends for another's queue. `ioc` is the first thread's and also the listener's and the
  // shutdown timers'; the others are kept running by their guards until `ioc` has finished.
  net::io_context ioc;
  std::vector<std::unique_ptr<net::io_context>> more_contexts;
  std::vector<net::executor_work_guard<net::io_context::executor_type>> more_guards;
  std::atomic<size_t> next_context{0};
  // The I/O thread for the next connection (round robin), and its context: 0 is `ioc`'s.
  size_t NextThread() {
    return next_context.fetch_add(1, std::memory_order_relaxed) % (1 + more_contexts.size());
  }
  net::io_context& Context(size_t thread) { return thread == 0 ? ioc : *more_contexts[thread - 1]; }
  // Stops every I/O thread at once (the drain timeout).
  void StopAll() {
    ioc.stop();
    for (auto& context : more_contexts) context->stop();
  }
  // The acceptor and the shutdown timers are used from several threads (accepting, Shutdown,
  // Wait's watcher): all on this one strand.
  net::strand<net::io_context::executor_type> control;
  tcp::acceptor acceptor;
  net::steady_timer drain_timer;
  // Accepting again after a failed accept (out of descriptors), or at the limit when every
  // waiting connection is newer than kReclaimGrace: after a while, or when a connection ends
  // (accept_paused: the timer is waited on; SlotFreed cancels it).
  net::steady_timer accept_retry_timer;
  std::atomic<bool> accept_paused{false};
  TileService tiles;
  Api api;
};

}  // namespace planet::server
