// planet-server: the listener, the sessions and a clean shutdown around the Api (after Beast's
// advanced server example). Start() binds and runs; Shutdown() stops accepting, lets in-flight
// requests finish (up to drain_timeout) and closes idle connections; Wait() returns when done.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "planet/generator/status.h"
#include "planet/server/config.h"

namespace spdlog {
class logger;
}

namespace planet::server {

class TileService;
class Metrics;

enum class LogFormat { kText, kJson };

class Server {
 public:
  // Binds config.address:config.port and starts serving on config.io_threads threads.
  // Errors: an address that does not parse, a port in use, a web root that is not a directory.
  // Every request is logged on `logger` as one line (info level).
  static generator::StatusOr<std::unique_ptr<Server>> Start(
      const ServerConfig& config, std::shared_ptr<spdlog::logger> logger,
      LogFormat log_format = LogFormat::kText);
  ~Server();  // Shutdown() and Wait()
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  uint16_t port() const;
  // "http://127.0.0.1:8080/"
  std::string url() const;
  // The TCP congestion control its connections use, as the kernel names it ("cubic"): what
  // config.congestion_control chose on the listener ("" if the kernel would not say).
  const std::string& congestion_control() const;

  // Graceful: thread-safe, returns at once, idempotent.
  void Shutdown();
  // Blocks until every connection is closed (or drain_timeout passed after Shutdown) and the
  // I/O threads have stopped.
  void Wait();

  TileService& tiles();
  Metrics& metrics();

  struct State;

 private:
  explicit Server(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace planet::server
