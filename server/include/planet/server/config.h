// Server configuration: every flag of planet-server (server/main.cc) has a field here.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <thread>

namespace planet::server {

struct ServerConfig {
  std::string address = "127.0.0.1";
  uint16_t port = 8080;  // 0: any free port (Server::port() tells which)
  // Threads running the sockets (one per core, as nginx's `worker_processes auto`); generation
  // has its own.
  int io_threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  size_t max_queued_generations = 256;
  size_t cache_bytes = size_t{512} << 20;
  std::string web_root;  // static files of the viewer; empty: none
  std::string cors_origin = "*";
  size_t max_connections = 1024;
  size_t max_target_bytes = 2048;   // longer request targets: 414
  size_t max_header_bytes = 16384;  // longer request line + headers: 431
  size_t max_pipeline = 8;          // requests read ahead of their responses, per connection
  std::chrono::milliseconds header_timeout{10000};  // to read one request's headers
  std::chrono::milliseconds idle_timeout{30000};    // between requests on a kept-alive connection
  std::chrono::milliseconds drain_timeout{30000};   // for in-flight requests at shutdown
  // TCP congestion control of every connection: "auto" (cubic on a loopback address, where
  // pacing buys nothing; the system's elsewhere), "system", or an algorithm's name.
  std::string congestion_control = "auto";
  // The level-of-detail stream (proto/STREAM.md §3).
  size_t max_streams = 256;                               // within max_connections
  size_t stream_max_queued_bytes = size_t{8} << 20;       // tile bytes queued to send, per stream
  std::chrono::milliseconds stream_write_timeout{10000};  // a stalled frame closes the stream
};

}  // namespace planet::server
