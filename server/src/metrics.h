// Request metrics in the Prometheus text exposition format (GET /metrics).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>

#include "histogram.h"
#include "request.h"
#include "tile_service.h"

namespace planet::server {

class Metrics {
 public:
  // Upper bounds of the latency histogram's buckets, in seconds.
  static constexpr std::array<double, 14> kBuckets = {
      0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0};

  void RequestStarted() { in_flight_.fetch_add(1, std::memory_order_relaxed); }
  // `route` is a RouteName, or "invalid" for targets that did not parse; `status` 499: the
  // client was gone before its reply was written.
  void RequestFinished(const char* route, unsigned status, double seconds);
  // A cached tile written by the session's hit path: counted as RequestFinished("tile", 200,
  // seconds) counts it, with atomics instead of the lock (a hit's cost per request is the point).
  void TileHitFinished(double seconds);

  // HTTP connections (a stream's, once upgraded, is counted by the stream metrics instead).
  void ConnectionOpened() { connections_.fetch_add(1, std::memory_order_relaxed); }
  void ConnectionEnded() { connections_.fetch_sub(1, std::memory_order_relaxed); }
  // Why a connection was closed with no reply owed: the client left half-way through a request
  // (kAbandoned), sent no complete request in time (kHeaderTimeout), was idle too long between
  // requests (kIdleTimeout), or its slot was given to a new connection at max_connections
  // (kReclaimed). These are not requests: no reply was sent.
  enum class Closed { kAbandoned, kHeaderTimeout, kIdleTimeout, kReclaimed };
  void ConnectionClosed(Closed why) {
    closed_[static_cast<size_t>(why)].fetch_add(1, std::memory_order_relaxed);
  }

  // The level-of-detail streams (proto/STREAM.md).
  void StreamOpened() {
    RequestStarted();
    streams_.fetch_add(1, std::memory_order_relaxed);
  }
  void StreamClosed() { streams_.fetch_sub(1, std::memory_order_relaxed); }
  void AddStreamQueuedBytes(int64_t delta) {
    stream_queued_bytes_.fetch_add(delta, std::memory_order_relaxed);
  }
  void StreamTileSent() { stream_tiles_sent_.fetch_add(1, std::memory_order_relaxed); }
  void StreamTileCancelled() { stream_tiles_cancelled_.fetch_add(1, std::memory_order_relaxed); }
  int64_t open_streams() const { return streams_.load(std::memory_order_relaxed); }
  int64_t stream_queued_bytes() const {
    return stream_queued_bytes_.load(std::memory_order_relaxed);
  }

  // Everything, including the tile service's cache and generation counters.
  std::string Render(const TileService& tiles) const;

 private:
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, unsigned>, uint64_t> requests_;
  std::map<std::string, Histogram> latency_;
  // The hit path's tile replies (TileHitFinished): per latency bucket (not cumulative; the last
  // is above every bound), and the sum of their latencies in nanoseconds.
  std::array<std::atomic<uint64_t>, kBuckets.size() + 1> tile_hits_{};
  std::atomic<uint64_t> tile_hit_nanos_{0};
  std::atomic<int64_t> in_flight_{0};
  std::atomic<int64_t> connections_{0};
  std::array<std::atomic<uint64_t>, 4> closed_{};
  std::atomic<int64_t> streams_{0};
  std::atomic<int64_t> stream_queued_bytes_{0};
  std::atomic<uint64_t> stream_tiles_sent_{0};
  std::atomic<uint64_t> stream_tiles_cancelled_{0};
};

}  // namespace planet::server
