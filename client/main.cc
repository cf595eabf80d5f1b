// planet-client: a game client's life in one command. `planet-client fly` flies a camera over a
// planet served by planet-server, calling Client::Update 30 times a second, prints one JSON line
// per second and a summary line at the end (README "Game clients"). Flags: planet-client --help.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "planet/client/client.h"
#include "planet/client/flight.h"
#include "planet/flags/numeric_flags.h"

namespace {

using nlohmann::json;
using planet::client::Client;
using planet::client::ClientOptions;
using planet::client::Clock;
using planet::client::FlightPath;

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const size_t rank =
      static_cast<size_t>(std::ceil(p / 100.0 * static_cast<double>(values.size())));
  return values[std::clamp<size_t>(rank, 1, values.size()) - 1];
}

int Fly(const ClientOptions& options, const std::string& camera_path, double seconds, double hz,
        bool quiet, bool settle, double clearance) {
  auto path = camera_path.empty()
                  ? planet::generator::StatusOr<FlightPath>(FlightPath::DefaultOrbit(seconds))
                  : FlightPath::Load(camera_path);
  if (!path.ok()) {
    std::cerr << "planet-client: " << path.status().ToString() << "\n";
    return 1;
  }
  auto client = Client::Connect(options);
  if (!client.ok()) {
    std::cerr << "planet-client: " << client.status().ToString() << "\n";
    return 1;
  }
  Client& c = **client;
  const double flight = std::min(seconds, path->duration() > 0 ? path->duration() : seconds);
  const auto start = Clock::now();
  const auto period = std::chrono::duration<double>(1.0 / hz);
  int max_level = 0, next_report = 1;
  size_t frames = 0, bad_frames = 0, triangles = 0, max_triangles = 0, lifted_frames = 0;
  double min_altitude = std::numeric_limits<double>::infinity();
  const planet::client::LocalQueries queries = c.queries();
  // The ground is the mesh the client draws under the camera: leaves of the deepest drawn tiles.
  int ground_level = 1 + options.lod.tile_depth;
  std::string first_problem;
  for (auto next = start;; next += std::chrono::duration_cast<Clock::duration>(period)) {
    std::this_thread::sleep_until(next);
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    planet::proto::Camera camera = path->At(std::min(t, flight));
    const planet::client::GroundClearance ground =
        planet::client::KeepAboveGround(queries, ground_level, clearance, camera);
    lifted_frames += ground.lifted;
    min_altitude = std::min(min_altitude, ground.altitude);
    const planet::client::Frame frame = c.Update(camera);
    ground_level = std::min(planet::generator::Path::kMaxLevel,
                            std::max(1, frame.max_level) + options.lod.tile_depth);
    ++frames;
    if (!frame.check.crack_free()) {
      if (bad_frames++ == 0) first_problem = frame.check.problem;
    }
    max_level = std::max(max_level, frame.max_level);
    triangles = frame.triangles;
    max_triangles = std::max(max_triangles, frame.triangles);
    if (c.transport_stats().closed) {
      std::cerr << "planet-client: " << c.transport_stats().last_error << "\n";
      return 1;
    }
    if (!quiet && t >= next_report) {
      std::map<std::string, int> levels;
      for (const auto& tile : frame.tiles) ++levels[std::to_string(tile.path.level())];
      const auto stats = c.stats();
      const double altitude =
          std::hypot(camera.position[0], camera.position[1], camera.position[2]) - 1;
      std::cout << json{{"t", std::round(t * 1000) / 1000},
                        {"altitude", altitude},
                        {"ground_height", ground.ground_height},
                        {"above_ground", ground.altitude},
                        {"tiles_drawn", frame.tiles.size()},
                        {"selected", frame.selected},
                        {"missing", frame.missing},
                        {"in_flight", frame.in_flight},
                        {"max_level", frame.max_level},
                        {"levels", levels},
                        {"triangles", frame.triangles},
                        {"received", stats.tiles_received},
                        {"bytes", stats.bytes}}
                       .dump()
                << std::endl;
      ++next_report;
    }
    // --settle: hold the last camera until every selected tile is there (at most a minute).
    if (t >= flight && (!settle || frame.missing == 0 || t > flight + 60)) break;
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  const auto stats = c.stats();
  const auto transport = c.transport_stats();
  json summary = {{"transport", c.transport_name()},
                  {"seconds", elapsed},
                  {"frames", frames},
                  {"tiles_requested", stats.tiles_requested},
                  {"tiles_received", stats.tiles_received},
                  {"tiles_cancelled", stats.tiles_cancelled},
                  {"tiles_failed", stats.tiles_failed},
                  {"late_tiles", stats.late_tiles + transport.late_tiles},
                  {"bytes", stats.bytes},
                  {"tiles_per_s", static_cast<double>(stats.tiles_received) / elapsed},
                  {"bytes_per_s", static_cast<double>(stats.bytes) / elapsed},
                  {"latency_ms_p50", Percentile(stats.latency_ms, 50)},
                  {"latency_ms_p99", Percentile(stats.latency_ms, 99)},
                  {"max_level", max_level},
                  {"triangles", triangles},
                  {"max_triangles", max_triangles},
                  {"cache_bytes", c.cache().bytes()},
                  {"crack_free", bad_frames == 0},
                  {"min_above_ground", min_altitude},
                  {"lifted_frames", lifted_frames},
                  {"bad_frames", bad_frames}};
  if (!first_problem.empty()) summary["first_problem"] = first_problem;
  if (transport.server_errors > 0) summary["server_errors"] = transport.server_errors;
  std::cout << summary.dump() << std::endl;
  return 0;
}

int Main(int argc, char** argv) {
  CLI::App app{"planet-client: stream a planet from planet-server like a game would",
               "planet-client"};
  app.require_subcommand(1);
  CLI::App* fly = app.add_subcommand(
      "fly",
      "Fly a camera (built-in: half an orbit descending from 3 planet radii to 1.001) and print "
      "one JSON line per second, then a summary line");
  ClientOptions options;
  std::string camera_path, transport = "auto", format = "fpt";
  double seconds = 30, hz = 30;
  bool quiet = false;
  int depth = options.lod.tile_depth;
  fly->add_option("--server", options.server, "planet-server URL")->capture_default_str();
  using planet::flags::AddNumber;
  AddNumber(*fly, "--seed", options.seed, "Planet seed, a decimal integer in [0, 2^64)");
  fly->add_option("--planet-query", options.planet_query,
                  "Extra planet parameters, e.g. roughness=0.5&water=0.3");
  fly->add_option("--camera-path", camera_path,
                  "Text file of camera keys, one `t x y z [fx fy fz]` per line (seconds, planet "
                  "radii; without a direction the camera looks at the centre)")
      ->check(CLI::ExistingFile);
  AddNumber(*fly, "--seconds", seconds,
            "Flight length bound (the built-in flight takes it all), 0.001..86400", 0.001, 86400.0);
  fly->add_option("--transport", transport,
                  "stream (WebSocket, proto/STREAM.md), http (per-tile GETs, keep-alive) or auto "
                  "(stream, falling back to http)")
      ->check(CLI::IsMember({"auto", "stream", "http"}))
      ->capture_default_str();
  fly->add_option("--format", format, "Tile format")
      ->check(CLI::IsMember({"fpt", "glb", "drc"}))
      ->capture_default_str();
  AddNumber(*fly, "--depth", depth, "Tile depth (4^depth triangles a tile), 1..8", 1, 8);
  AddNumber(*fly, "--max-screen-error", options.lod.max_screen_error_px,
            "Refine while the screen-space error exceeds this many pixels, 0.01..10000", 0.01,
            10000.0);
  AddNumber(*fly, "--max-tiles", options.lod.max_nodes, "Refinement budget in tiles (>= 1)",
            size_t{1});
  AddNumber(*fly, "--hz", hz, "Updates per second, 1..1000", 1.0, 1000.0);
  AddNumber(*fly, "--http-connections", options.http_connections,
            "Kept-alive connections of the http transport, 1..64", 1, 64);
  AddNumber(*fly, "--cache-bytes", options.cache_bytes, "Client tile cache budget in bytes");
  fly->add_flag("--quiet", quiet, "Only the summary line");
  double clearance = 1e-4;
  AddNumber(*fly, "--clearance", clearance,
            "Least height above the ground (SurfaceAt of the drawn leaf level) in planet radii, "
            "0..1: a lower camera is lifted",
            0.0, 1.0);
  bool settle = false;
  fly->add_flag("--settle", settle,
                "After the flight, hold the last camera until every selected tile has arrived");
  CLI11_PARSE(app, argc, argv);

  options.lod.tile_depth = depth;
  options.format = *planet::proto::ParseFormat(format);
  options.transport = transport == "stream" ? planet::client::TransportKind::kStream
                      : transport == "http" ? planet::client::TransportKind::kHttp
                                            : planet::client::TransportKind::kAuto;
  return Fly(options, camera_path, seconds, hz, quiet, settle, clearance);
}

}  // namespace

int main(int argc, char** argv) { return Main(argc, argv); }
