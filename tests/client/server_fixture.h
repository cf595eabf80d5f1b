// What the client tests share: an in-process planet-server on 127.0.0.1, port 0 (the server
// tests' StartServer), a gate that holds tile generations, and a collector of arrivals.
#pragma once

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "generation_gate.h"
#include "planet/client/transport.h"
#include "planet/server/server.h"
#include "test_client.h"
#include "tile_service.h"

namespace planet::client::testing {

using server::testing::GenerationGate;
using server::testing::StartServer;
using server::testing::TestConfig;
using std::chrono::milliseconds;

inline ServerAddress AddressOf(const server::Server& server) {
  return ServerAddress{"127.0.0.1", std::to_string(server.port())};
}
inline std::string UrlOf(const server::Server& server) {
  return "http://127.0.0.1:" + std::to_string(server.port());
}

// Collects a transport's arrivals (from its I/O thread).
class Arrivals {
 public:
  Transport::ArrivalCallback Callback() {
    return [this](TileArrival arrival) {
      std::lock_guard lock(mutex_);
      arrivals_.push_back(std::move(arrival));
      cv_.notify_all();
    };
  }
  // Waits for `n` arrivals in all; false on timeout.
  bool WaitFor(size_t n, milliseconds timeout = milliseconds(30000)) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return arrivals_.size() >= n; });
  }
  std::vector<TileArrival> Get() {
    std::lock_guard lock(mutex_);
    return arrivals_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<TileArrival> arrivals_;
};

inline TileKey Key(const char* path, int depth = 3) {
  return TileKey{*Path::FromString(path), depth, proto::Format::kFpt, true};
}

}  // namespace planet::client::testing
