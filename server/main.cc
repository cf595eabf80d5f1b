// planet-server: Fractal Planet tiles over HTTP (docs/api.md). Flags: planet-server --help.
#include <malloc.h>
#include <signal.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

#include "planet/flags/numeric_flags.h"
#include "planet/server/server.h"
#include "tile_service.h"

namespace {

using planet::server::LogFormat;
using planet::server::ServerConfig;

// Warms the default planet (seed 0, the paper's Fig. 9) so that the first visitor does not wait:
// its metadata and what the viewer (web/) asks for first — the whole planet, then its four faces
// with skirts, at the default depth, as glb and fpt.
void Prewarm(planet::server::TileService& tiles) {
  planet::server::PlanetKey planet;
  tiles.GetPlanet(planet, [](auto) {});
  for (auto format : {planet::proto::Format::kGlb, planet::proto::Format::kFpt}) {
    planet::server::TileKey key;
    key.planet = planet;
    key.depth = planet::server::kDefaultTileDepth;
    key.format = format;
    tiles.GetTile(key, /*accepts_gzip=*/false, [](planet::server::TileResult) {});
    key.skirts = true;
    for (const char* face : {"L", "T", "C", "R"}) {
      key.path = *planet::generator::Path::FromString(face);
      tiles.GetTile(key, /*accepts_gzip=*/false, [](planet::server::TileResult) {});
    }
  }
}

// The viewer installed beside the binary by `cmake --install` (<prefix>/bin/planet-server and
// <prefix>/share/fractal-planet/web/), or empty where there is none (a build tree).
std::string InstalledWebRoot() {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return {};
  const std::filesystem::path web = exe.parent_path().parent_path() / "share/fractal-planet/web";
  if (!std::filesystem::is_regular_file(web / "index.html", error)) return {};
  return web.string();
}

int Main(int argc, char** argv) {
  ServerConfig config;
  std::string log_level = "info", log_format = "text";
  bool prewarm = true;
  CLI::App app{"planet-server: Fractal Planet tiles over HTTP/1.1 (docs/api.md)", "planet-server"};
  using planet::flags::AddDuration;
  using planet::flags::AddNumber;
  constexpr int64_t kDayMs = 24 * 3600 * 1000;  // the longest timeout taken
  app.add_option("--address", config.address, "Address to listen on")->capture_default_str();
  AddNumber(app, "--port", config.port, "Port; 0 picks a free one (logged)");
  AddNumber(app, "--threads", config.io_threads, "I/O threads, 1..256", 1, 256);
  AddNumber(app, "--workers", config.workers, "Generation threads, 1..256", 1, 256);
  AddNumber(app, "--queue", config.max_queued_generations,
            "Generations that may wait for a worker; beyond it: 503");
  AddNumber(app, "--cache-bytes", config.cache_bytes, "Tile cache budget in bytes");
  app.add_option("--web-root", config.web_root,
                 "Directory of the viewer's static files (default: the installed viewer, "
                 "<prefix>/share/fractal-planet/web, if there is one)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--cors-origin", config.cors_origin,
                 "Access-Control-Allow-Origin; empty disables CORS")
      ->capture_default_str();
  AddNumber(app, "--max-connections", config.max_connections, "Open connections at most");
  AddDuration(app, "--header-timeout-ms", config.header_timeout, "Time to send a request's headers",
              kDayMs);
  AddDuration(app, "--idle-timeout-ms", config.idle_timeout, "Keep-alive idle time", kDayMs);
  AddDuration(app, "--drain-timeout-ms", config.drain_timeout,
              "Time in-flight requests get at shutdown", kDayMs);
  app.add_option("--congestion-control", config.congestion_control,
                 "TCP congestion control: auto (cubic when listening on loopback, where BBR's "
                 "pacing only costs; the system's elsewhere), system, or an algorithm's name")
      ->capture_default_str();
  AddNumber(app, "--max-streams", config.max_streams,
            "Level-of-detail streams (WebSockets) at most, within --max-connections");
  AddNumber(app, "--stream-queue-bytes", config.stream_max_queued_bytes,
            "Tile bytes queued to send per stream before it waits for the client");
  AddDuration(app, "--stream-write-timeout-ms", config.stream_write_timeout,
              "A stream frame not written in this time drops the client", kDayMs);
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  app.add_option("--log-format", log_format, "text or json (one object per line)")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  app.add_flag("!--no-prewarm", prewarm, "Do not generate the default planet's tiles at start");
  CLI11_PARSE(app, argc, argv);
  if (app.count("--web-root") == 0) config.web_root = InstalledWebRoot();

  auto logger = spdlog::stdout_logger_mt("planet-server");
  logger->set_level(spdlog::level::from_str(log_level));
  const LogFormat format = log_format == "json" ? LogFormat::kJson : LogFormat::kText;
  logger->set_pattern(format == LogFormat::kJson ? "%v" : "%Y-%m-%dT%H:%M:%S.%e %l %v");
  logger->flush_on(spdlog::level::info);

  // SIGINT and SIGTERM are taken by this thread alone (sigwait), so block them before any
  // thread starts; the threads inherit the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  auto server = planet::server::Server::Start(config, logger, format);
  if (!server.ok()) {
    std::fprintf(stderr, "planet-server: error: %s\n", server.status().message().c_str());
    return 1;
  }
  const std::string url = (*server)->url();
  if (format == LogFormat::kJson) {
    logger->info(
        "{{\"event\":\"listening\",\"url\":\"{}\",\"port\":{},\"congestion_control\":\"{}\"}}", url,
        (*server)->port(), (*server)->congestion_control());
  } else {
    // "(port N)" as it was: scripts (web/e2e/harness.mjs) find the port by it.
    logger->info("listening on {} (port {}); open {} in a browser; TCP congestion control {}", url,
                 (*server)->port(), url, (*server)->congestion_control());
  }
  if (prewarm) Prewarm((*server)->tiles());

  int signal_number = 0;
  sigwait(&signals, &signal_number);
  if (format == LogFormat::kJson) {
    logger->info("{{\"event\":\"draining\",\"signal\":{}}}", signal_number);
  } else {
    logger->info("signal {}: draining in-flight requests", signal_number);
  }
  (*server)->Shutdown();
  (*server)->Wait();
  logger->info(format == LogFormat::kJson ? "{\"event\":\"stopped\"}" : "stopped");
  return 0;
}

}  // namespace

// glibc's malloc gives large freed blocks back to the system (mmap threshold, heap trimming), so
// every generation pays page faults on fresh memory for its buffers (~1 ms for a depth-8 glb;
// perf shows sysmalloc and page-table work on the workers). A long-running server reuses them:
// blocks up to 64 MiB come from the heap, and up to 256 MiB of free heap is kept.
void TuneAllocator() {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

int main(int argc, char** argv) {
  TuneAllocator();
  return Main(argc, argv);
}
