#include "metrics.h"

#include <cstdio>

#include "send_memory.h"

namespace planet::server {
namespace {

std::string Format(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

// The series of one histogram (`labels` like `route="tile"`, or empty) after its HELP and TYPE.
void AppendHistogram(std::string& out, const std::string& name, const std::string& labels,
                     const Histogram& h) {
  const std::string before_le = "{" + labels + (labels.empty() ? "" : ",");
  const std::string braced = labels.empty() ? "" : "{" + labels + "}";
  for (size_t i = 0; i < h.bounds().size(); ++i) {
    out += name + "_bucket" + before_le + "le=\"" + Format(h.bounds()[i]) + "\"} " +
           std::to_string(h.counts()[i]) + "\n";
  }
  out += name + "_bucket" + before_le + "le=\"+Inf\"} " + std::to_string(h.count()) + "\n";
  out += name + "_sum" + braced + " " + Format(h.sum()) + "\n";
  out += name + "_count" + braced + " " + std::to_string(h.count()) + "\n";
}

}  // namespace

void Metrics::RequestFinished(const char* route, unsigned status, double seconds) {
  in_flight_.fetch_sub(1, std::memory_order_relaxed);
  std::lock_guard lock(mutex_);
  ++requests_[{route, status}];
  latency_.try_emplace(route, kBuckets).first->second.Observe(seconds);
}

void Metrics::TileHitFinished(double seconds) {
  in_flight_.fetch_sub(1, std::memory_order_relaxed);
  size_t bucket = 0;
  while (bucket < kBuckets.size() && seconds > kBuckets[bucket]) ++bucket;
  tile_hits_[bucket].fetch_add(1, std::memory_order_relaxed);
  tile_hit_nanos_.fetch_add(static_cast<uint64_t>(seconds * 1e9), std::memory_order_relaxed);
}

std::string Metrics::Render(const TileService& tiles) const {
  std::string out;
  {
    std::lock_guard lock(mutex_);
    // The hit path's tiles, counted apart, join the route "tile" (a copy: Render changes nothing).
    auto requests = requests_;
    auto latency = latency_;
    std::array<uint64_t, kBuckets.size() + 1> hits{};
    uint64_t hit_count = 0;
    for (size_t i = 0; i < hits.size(); ++i) {
      hits[i] = tile_hits_[i].load(std::memory_order_relaxed);
      hit_count += hits[i];
    }
    if (hit_count > 0) {
      requests[{RouteName(Route::kTile), 200}] += hit_count;
      latency.try_emplace(RouteName(Route::kTile), kBuckets)
          .first->second.Add(hits, static_cast<double>(tile_hit_nanos_.load()) * 1e-9);
    }
    out += "# HELP planet_http_requests_total HTTP requests answered, by route and status.\n";
    out += "# TYPE planet_http_requests_total counter\n";
    for (const auto& [key, count] : requests) {
      out += "planet_http_requests_total{route=\"" + key.first + "\",status=\"" +
             std::to_string(key.second) + "\"} " + std::to_string(count) + "\n";
    }
    out +=
        "# HELP planet_http_request_duration_seconds Time from request read to response "
        "written.\n";
    out += "# TYPE planet_http_request_duration_seconds histogram\n";
    for (const auto& [route, h] : latency) {
      AppendHistogram(out, "planet_http_request_duration_seconds", "route=\"" + route + "\"", h);
    }
  }
  const TileCache::Stats cache = tiles.cache_stats();
  auto metric = [&](const char* name, const char* type, const char* help, double value) {
    out += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " " + type + "\n" +
           name + " " + Format(value) + "\n";
  };
  metric("planet_http_in_flight_requests", "gauge", "Requests being answered now.",
         static_cast<double>(in_flight_.load(std::memory_order_relaxed)));
  metric("planet_http_connections", "gauge", "HTTP connections open (not counting streams).",
         static_cast<double>(connections_.load(std::memory_order_relaxed)));
  out +=
      "# HELP planet_http_connections_closed_total Connections closed with no reply owed, by "
      "why: the client left half-way through a request (abandoned), sent no whole request in "
      "time (header_timeout), was idle between requests too long (idle_timeout), or its slot went "
      "to a new connection at --max-connections (reclaimed).\n"
      "# TYPE planet_http_connections_closed_total counter\n";
  constexpr const char* kClosedReasons[] = {"abandoned", "header_timeout", "idle_timeout",
                                            "reclaimed"};
  for (size_t i = 0; i < closed_.size(); ++i) {
    out += std::string("planet_http_connections_closed_total{reason=\"") + kClosedReasons[i] +
           "\"} " + std::to_string(closed_[i].load(std::memory_order_relaxed)) + "\n";
  }
  metric("planet_cache_hits_total", "counter", "Tile cache hits.", static_cast<double>(cache.hits));
  metric("planet_cache_misses_total", "counter", "Tile cache misses.",
         static_cast<double>(cache.misses));
  metric("planet_cache_evictions_total", "counter", "Tiles evicted to stay within the budget.",
         static_cast<double>(cache.evictions));
  metric("planet_cache_bytes", "gauge", "Bytes held by the tile cache.",
         static_cast<double>(cache.bytes));
  metric("planet_cache_entries", "gauge", "Tiles held by the tile cache.",
         static_cast<double>(cache.entries));
  metric("planet_generations_total", "counter", "Subtrees generated and encoded.",
         static_cast<double>(tiles.generations()));
  metric("planet_measurements_total", "counter",
         "Planets measured (sea level and height range) for metadata and tiles.",
         static_cast<double>(tiles.measurements()));
  metric("planet_streams", "gauge", "Open level-of-detail streams (WebSockets).",
         static_cast<double>(streams_.load(std::memory_order_relaxed)));
  metric("planet_stream_queued_bytes", "gauge", "Bytes queued to send on all streams.",
         static_cast<double>(stream_queued_bytes_.load(std::memory_order_relaxed)));
  metric("planet_stream_tiles_sent_total", "counter", "Tiles sent on streams.",
         static_cast<double>(stream_tiles_sent_.load(std::memory_order_relaxed)));
  metric("planet_stream_tiles_cancelled_total", "counter", "Stream wants cancelled by clients.",
         static_cast<double>(stream_tiles_cancelled_.load(std::memory_order_relaxed)));
  out +=
      "# HELP planet_generation_duration_seconds Time of each generation (build and encode) on a "
      "worker.\n# TYPE planet_generation_duration_seconds histogram\n";
  AppendHistogram(out, "planet_generation_duration_seconds", "", tiles.generation_times());
  const SendMemory::Stats memory = SendMemory::Global().stats();
  out +=
      "# HELP planet_send_memory_bytes Memory for cached tiles' bytes (send memory), by state.\n"
      "# TYPE planet_send_memory_bytes gauge\n";
  out += "planet_send_memory_bytes{state=\"in_use\"} " +
         Format(static_cast<double>(memory.in_use)) + "\n";
  out += "planet_send_memory_bytes{state=\"free\"} " +
         Format(static_cast<double>(memory.free_warm + memory.free_cold)) + "\n";
  metric("planet_send_memory_mapped_bytes", "gauge",
         "Memory mapped for send memory (in use, free, and not yet carved).",
         static_cast<double>(memory.mapped));
  metric("planet_generation_queue_length", "gauge", "Generations waiting for a worker.",
         static_cast<double>(tiles.queued()));
  return out;
}

}  // namespace planet::server
