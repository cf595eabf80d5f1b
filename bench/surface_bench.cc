// Query benchmarks (planet-bench): SurfaceAt, Raycast and the lattice in-process, and POST
// heights end to end against an in-process planet-server over a kept-alive loopback connection.
// Figures and commands: docs/benchmarks.md, "Queries".
#include <benchmark/benchmark.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "planet/generator/lattice.h"
#include "planet/generator/surface.h"
#include "planet/proto/numbers.h"
#include "planet/server/config.h"
#include "planet/server/server.h"

namespace planet::generator {
namespace {

const Planet& Fig9Planet() {
  static const Planet planet = *Planet::Create(PlanetParams{});
  return planet;
}

std::vector<Vec3d> RandomDirections(size_t count) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal;
  std::vector<Vec3d> dirs(count);
  for (Vec3d& d : dirs) d = {normal(rng), normal(rng), normal(rng)};
  return dirs;
}

void BM_SurfaceAt(benchmark::State& state) {
  const int level = static_cast<int>(state.range(0));
  const std::vector<Vec3d> dirs = RandomDirections(4096);
  size_t i = 0;
  for (auto _ : state) {
    auto surface = SurfaceAt(Fig9Planet(), dirs[i++ & 4095], level);
    benchmark::DoNotOptimize(surface->height);
  }
  state.counters["queries_per_second"] =
      benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SurfaceAt)->Arg(12)->Arg(20)->Arg(30);

// The same 4,096 directions through SurfaceAtBatch, 256 a call (the rate counts directions).
void BM_SurfaceAtBatch(benchmark::State& state) {
  const int level = static_cast<int>(state.range(0));
  const std::vector<Vec3d> dirs = RandomDirections(4096);
  constexpr size_t kBatch = 256;
  size_t i = 0;
  for (auto _ : state) {
    const auto surfaces =
        SurfaceAtBatch(Fig9Planet(), std::span(dirs).subspan(i++ * kBatch & 4095, kBatch), level);
    benchmark::DoNotOptimize(surfaces.back()->height);
  }
  state.counters["queries_per_second"] =
      benchmark::Counter(kBatch, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SurfaceAtBatch)->Arg(12)->Arg(20)->Arg(30);

// Rays from 1.05 planet radii down at 45° to the vertical: a game's picking or a bullet.
void BM_Raycast(benchmark::State& state) {
  const int level = static_cast<int>(state.range(0));
  const std::vector<Vec3d> dirs = RandomDirections(1024);
  std::vector<std::pair<Vec3d, Vec3d>> rays;
  for (const Vec3d& d : dirs) {
    const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const Vec3d u = {d[0] / n, d[1] / n, d[2] / n};
    const Vec3d side = {u[1], -u[0], 0.0};
    rays.push_back({{u[0] * 1.05, u[1] * 1.05, u[2] * 1.05},
                    {side[0] - u[0], side[1] - u[1], side[2] - u[2]}});
  }
  size_t i = 0, hits = 0;
  for (auto _ : state) {
    const auto& [origin, dir] = rays[i++ & 1023];
    auto hit = Raycast(Fig9Planet(), origin, dir, level, std::numeric_limits<double>::infinity());
    hits += hit.ok() && hit->has_value();
    benchmark::DoNotOptimize(hit);
  }
  state.counters["rays_per_second"] =
      benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["hit_fraction"] = static_cast<double>(hits) / static_cast<double>(i);
}
BENCHMARK(BM_Raycast)->Arg(12)->Arg(20)->Unit(benchmark::kMicrosecond);

void BM_Lattice(benchmark::State& state) {
  const int level = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto lattice = BuildLattice(Fig9Planet(), level);
    benchmark::DoNotOptimize(lattice->neighbours.data());
  }
  state.counters["cells"] = static_cast<double>((size_t{1} << (2 * level)) / 2 + 2);
}
BENCHMARK(BM_Lattice)->Arg(6)->Arg(8)->Unit(benchmark::kMillisecond);

// One POST /v1/planets/0/heights of `count` directions at level 20, request written and the
// answer read back on one kept-alive connection: the server parses the JSON body, runs
// SurfaceAt on a generation worker (--workers 1) and writes the heights.
void BM_PostHeights(benchmark::State& state) {
  namespace beast = boost::beast;
  namespace http = beast::http;
  using tcp = boost::asio::ip::tcp;
  const size_t count = static_cast<size_t>(state.range(0));
  server::ServerConfig config;
  config.port = 0;
  config.workers = 1;
  auto logger =
      std::make_shared<spdlog::logger>("bench", std::make_shared<spdlog::sinks::null_sink_mt>());
  auto started = server::Server::Start(config, logger);
  if (!started.ok()) {
    state.SkipWithError("the server did not start");
    return;
  }
  std::unique_ptr<server::Server> srv = std::move(*started);
  std::string body = R"({"level":20,"dirs":[)";
  const std::vector<Vec3d> dirs = RandomDirections(count);
  for (size_t i = 0; i < count; ++i) {
    body += i ? ",[" : "[";
    for (int k = 0; k < 3; ++k) {
      if (k) body += ',';
      proto::AppendJsonDouble(body, dirs[i][k]);
    }
    body += ']';
  }
  body += "]}";
  boost::asio::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.connect(tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), srv->port()));
  http::request<http::string_body> request(http::verb::post, "/v1/planets/0/heights", 11);
  request.set(http::field::host, "127.0.0.1");
  request.set(http::field::content_type, "application/json");
  request.body() = body;
  request.prepare_payload();
  beast::flat_buffer buffer;
  for (auto _ : state) {
    http::write(stream, request);
    http::response_parser<http::string_body> parser;
    parser.body_limit(std::numeric_limits<uint64_t>::max());
    http::read(stream, buffer, parser);
    if (parser.get().result_int() != 200) {
      state.SkipWithError("the POST failed");
      break;
    }
    benchmark::DoNotOptimize(parser.get().body().data());
  }
  state.counters["dirs_per_second"] =
      benchmark::Counter(static_cast<double>(count), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["request_bytes"] = static_cast<double>(body.size());
}
BENCHMARK(BM_PostHeights)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace planet::generator
