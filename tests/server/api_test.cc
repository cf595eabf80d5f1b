// Every endpoint over a real socket: planet metadata, tiles (bit for bit what the generator and
// the encoders produce), neighbours, health, metrics, and keep-alive.
#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "planet/proto/formats.h"
#include "request.h"
#include "test_client.h"

namespace planet::server::testing {
namespace {

using Json = nlohmann::json;

class ApiTest : public SharedServerTest<ApiTest> {};

TileKey KeyOf(std::string_view target) {
  auto parsed = ParseTarget(target);
  EXPECT_TRUE(parsed.ok() && parsed->route == Route::kTile) << target;
  return parsed.ok() ? parsed->tile : TileKey{};
}

proto::Tile LocalTile(const TileKey& key) {
  auto info = proto::MakePlanetInfo(key.planet.params, key.planet.water_fraction);
  EXPECT_TRUE(info.ok());
  auto tile = proto::BuildTile(*info, key.path, key.depth, key.skirts);
  EXPECT_TRUE(tile.ok()) << tile.status().ToString();
  return std::move(*tile);
}

std::vector<double> Numbers(const std::string& header) {
  std::vector<double> out;
  std::stringstream in(header);
  for (std::string item; std::getline(in, item, ',');) out.push_back(std::stod(item));
  return out;
}

TEST_F(ApiTest, PlanetMetadataIsTheMeasuredPlanet) {
  const Response r = Fetch(port(), "/v1/planets/5?roughness=0.5&water=0.25");
  ASSERT_EQ(r.result_int(), 200u) << r.body();
  EXPECT_EQ(HeaderOf(r, "Content-Type"), "application/json");
  EXPECT_EQ(HeaderOf(r, "Cache-Control"), "public, max-age=31536000, immutable");
  const Json j = Json::parse(r.body());
  generator::PlanetParams params;
  params.seed = 5;
  params.roughness = 0.5;
  auto info = proto::MakePlanetInfo(params, 0.25);
  ASSERT_TRUE(info.ok());
  EXPECT_EQ(j["seed"], 5);
  EXPECT_EQ(j["roughness"].get<double>(), 0.5);
  EXPECT_EQ(j["variance"].get<double>(), params.variance);
  EXPECT_EQ(j["water_fraction"].get<double>(), 0.25);
  // Exactly the generator's numbers (JSON carries the shortest exact decimal).
  EXPECT_EQ(j["sea_level"].get<double>(), info->sea_level);
  EXPECT_EQ(j["min_height"].get<double>(), info->min_height);
  EXPECT_EQ(j["max_height"].get<double>(), info->max_height);
  EXPECT_LE(info->min_height, info->sea_level);
  EXPECT_LE(info->sea_level, info->max_height);
  EXPECT_EQ(j["heights_measured_at_level"], proto::kPlanetInfoLeafLevel);
  EXPECT_EQ(j["max_level"], Path::kMaxLevel);
  EXPECT_EQ(j["tile_depth"]["default"], kDefaultTileDepth);
  EXPECT_EQ(j["tile_depth"]["max"], kMaxTileDepth);
  EXPECT_EQ(j["formats"], Json::array({"glb", "drc", "fpt"}));
  EXPECT_EQ(j["format_versions"]["fpt"], proto::kFptFormatVersion);
  EXPECT_EQ(j["generation_version"], proto::kGenerationVersion);
  EXPECT_EQ(j["root_path"], "root");
  EXPECT_EQ(j["grid_limit"], Json({{"formats", {"glb", "drc"}}, {"max_steps", 4194304}}));
  EXPECT_EQ(j["urls"]["planet"], "/v1/planets/5?roughness=0.5&water=0.25");
  // Filled in, the templates are canonical targets: depth first (alphabetical), always spelled.
  EXPECT_EQ(j["urls"]["tile"],
            "/v1/planets/5/tiles/{path}.{format}?depth={depth}&roughness=0.5&water=0.25");
  EXPECT_EQ(j["urls"]["tile_with_skirts"],
            "/v1/planets/5/tiles/{path}.{format}?depth={depth}&roughness=0.5&skirts=1&water=0.25");
  EXPECT_EQ(j["urls"]["neighbors"], "/v1/planets/5/neighbors/{path}");
  // The tileset link is canonical too: a 200 as it is, not a redirect.
  EXPECT_EQ(j["urls"]["tileset"], "/v1/planets/5/tileset.json?roughness=0.5&water=0.25");
  EXPECT_EQ(Fetch(port(), j["urls"]["tileset"].get<std::string>()).result_int(), 200u);
}

TEST_F(ApiTest, TilesAreWhatTheGeneratorAndEncodersProduce) {
  const char* targets[] = {
      "/v1/planets/11/tiles/root.glb?depth=3",
      "/v1/planets/11/tiles/root.drc?depth=3",
      "/v1/planets/11/tiles/root.fpt?depth=3",
      "/v1/planets/11/tiles/CL.glb?depth=4&skirts=1",
      "/v1/planets/11/tiles/CL.drc?depth=4&skirts=1",
      "/v1/planets/11/tiles/CL.fpt?depth=4&skirts=1",
      "/v1/planets/12/tiles/T.glb?depth=5&roughness=0.8&variance=0.2&water=0.3",
      "/v1/planets/12/tiles/T.drc?depth=5&roughness=0.8&variance=0.2&water=0.3",
      "/v1/planets/12/tiles/T.fpt?depth=5&roughness=0.8&variance=0.2&water=0.3",
      "/v1/planets/13/tiles/LTCRLTCRLTCRLTCRLTCRLTCRLT.fpt?depth=4",
  };
  for (const char* target : targets) {
    SCOPED_TRACE(target);
    const TileKey key = KeyOf(target);
    const Response r = Fetch(port(), target);
    ASSERT_EQ(r.result_int(), 200u) << r.body();
    EXPECT_EQ(HeaderOf(r, "Content-Type"), proto::FormatMediaType(key.format));
    const proto::Tile tile = LocalTile(key);
    auto expected = proto::Encode(tile, key.format);
    ASSERT_TRUE(expected.ok());
    EXPECT_TRUE(r.body() == *expected) << "the served bytes differ from proto::Encode's";

    auto decoded = proto::Decode(r.body());
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    EXPECT_EQ(decoded->facts.path, key.path);
    EXPECT_EQ(decoded->facts.depth, key.depth);
    EXPECT_EQ(decoded->facts.skirts, key.skirts);
    EXPECT_EQ(decoded->facts.planet.params.seed, key.planet.params.seed);
    EXPECT_EQ(decoded->facts.planet.water_fraction, key.planet.water_fraction);
    EXPECT_EQ(decoded->triangles.size(), tile.triangles.size());
    EXPECT_EQ(decoded->positions.size(), tile.vertices.size());
    EXPECT_EQ(decoded->skirt_vertex_begin, tile.skirt_vertex_begin);
    EXPECT_EQ(decoded->skirt_triangle_begin, tile.skirt_triangle_begin);
  }
}

TEST_F(ApiTest, TileFactsTravelInHeaders) {
  for (const char* target :
       {"/v1/planets/14/tiles/RC.drc?depth=4&skirts=1",
        "/v1/planets/14/tiles/RC.fpt?depth=4&skirts=1", "/v1/planets/14/tiles/root.fpt?depth=2"}) {
    SCOPED_TRACE(target);
    const TileKey key = KeyOf(target);
    const Response r = Fetch(port(), target);
    ASSERT_EQ(r.result_int(), 200u) << r.body();
    const proto::TileFacts facts = LocalTile(key).facts;
    EXPECT_EQ(HeaderOf(r, "X-Planet-Path"), key.path.is_root() ? "root" : key.path.ToString());
    EXPECT_EQ(HeaderOf(r, "X-Planet-Depth"), std::to_string(key.depth));
    const std::vector<double> sphere = Numbers(HeaderOf(r, "X-Planet-Bounding-Sphere"));
    ASSERT_EQ(sphere.size(), 4u);
    EXPECT_EQ(sphere[0], facts.center[0]);
    EXPECT_EQ(sphere[1], facts.center[1]);
    EXPECT_EQ(sphere[2], facts.center[2]);
    EXPECT_EQ(sphere[3], facts.radius);
    const std::vector<double> heights = Numbers(HeaderOf(r, "X-Planet-Height-Range"));
    ASSERT_EQ(heights.size(), 2u);
    EXPECT_EQ(heights[0], facts.min_height);
    EXPECT_EQ(heights[1], facts.max_height);
    EXPECT_EQ(std::stod(HeaderOf(r, "X-Planet-Geometric-Error")), facts.geometric_error);
    EXPECT_EQ(std::stod(HeaderOf(r, "X-Planet-Position-Step")), facts.position_step);
    const uint32_t version =
        key.format == proto::Format::kDrc ? proto::kDrcFormatVersion : proto::kFptFormatVersion;
    EXPECT_EQ(HeaderOf(r, "X-Planet-Format-Version"), std::to_string(version));
    // Every fact header is readable by a cross-origin viewer: the default origin `*` allows no
    // credentials, so `*` exposes them all (the list for a named origin: reply_headers_test).
    EXPECT_EQ(HeaderOf(r, "Access-Control-Allow-Origin"), "*");
    EXPECT_EQ(HeaderOf(r, "Access-Control-Expose-Headers"), "*");
  }
}

TEST_F(ApiTest, NeighborsAreThePathsAcrossEachEdge) {
  for (const char* text : {"C", "LT", "RRCL", "TTTTTTTTTTTTTTTTTTTTTTTTTTTTTT"}) {
    SCOPED_TRACE(text);
    const Path path = *Path::FromString(text);
    const Response r = Fetch(port(), std::string("/v1/planets/3/neighbors/") + text);
    ASSERT_EQ(r.result_int(), 200u) << r.body();
    EXPECT_EQ(HeaderOf(r, "Content-Type"), "application/json");
    const Json j = Json::parse(r.body());
    EXPECT_EQ(j["path"], path.ToString());
    EXPECT_EQ(j["bottom"], path.bottom().ToString());
    EXPECT_EQ(j["left"], path.left().ToString());
    EXPECT_EQ(j["right"], path.right().ToString());
  }
}

TEST_F(ApiTest, HealthzAnswersOk) {
  const Response r = Fetch(port(), "/healthz");
  ASSERT_EQ(r.result_int(), 200u);
  EXPECT_EQ(Json::parse(r.body()), Json({{"status", "ok"}}));
  EXPECT_EQ(HeaderOf(r, "Cache-Control"), "no-store");
}

TEST_F(ApiTest, MetricsExposeRequestsCacheAndGenerations) {
  ASSERT_EQ(Fetch(port(), "/healthz").result_int(), 200u);
  ASSERT_EQ(Fetch(port(), "/v1/planets/0/neighbors/ZQ").result_int(), 400u);
  ASSERT_EQ(Fetch(port(), "/v1/planets/15/tiles/C.fpt?depth=2").result_int(), 200u);
  ASSERT_EQ(Fetch(port(), "/v1/planets/15/tiles/C.fpt?depth=2").result_int(), 200u);
  // A reply is counted when its write completes on the server, which may be just after the
  // client has read it: scrape until both tiles are counted (or give up after 5 s).
  Response r;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  do {
    r = Fetch(port(), "/metrics");
  } while (MetricValue(r.body(), R"(planet_http_requests_total{route="tile",status="200"})") < 2 &&
           std::chrono::steady_clock::now() < deadline);
  ASSERT_EQ(r.result_int(), 200u);
  EXPECT_EQ(HeaderOf(r, "Content-Type"), "text/plain; version=0.0.4");
  EXPECT_EQ(HeaderOf(r, "Cache-Control"), "no-store");
  const std::string& text = r.body();
  for (const char* type :
       {"# TYPE planet_http_requests_total counter",
        "# TYPE planet_http_request_duration_seconds histogram",
        "# TYPE planet_http_in_flight_requests gauge", "# TYPE planet_cache_hits_total counter",
        "# TYPE planet_cache_misses_total counter", "# TYPE planet_cache_evictions_total counter",
        "# TYPE planet_cache_bytes gauge", "# TYPE planet_generations_total counter",
        "# TYPE planet_generation_duration_seconds histogram",
        "# TYPE planet_send_memory_bytes gauge", "# TYPE planet_send_memory_mapped_bytes gauge"}) {
    EXPECT_NE(text.find(type), std::string::npos) << type;
  }
  EXPECT_GE(MetricValue(text, R"(planet_http_requests_total{route="healthz",status="200"})"), 1);
  EXPECT_GE(MetricValue(text, R"(planet_http_requests_total{route="invalid",status="400"})"), 1);
  EXPECT_GE(MetricValue(text, R"(planet_http_requests_total{route="tile",status="200"})"), 2);
  const double count =
      MetricValue(text, R"(planet_http_request_duration_seconds_count{route="tile"})");
  EXPECT_GE(count, 2);
  EXPECT_EQ(
      MetricValue(text, R"(planet_http_request_duration_seconds_bucket{route="tile",le="+Inf"})"),
      count);
  EXPECT_GE(MetricValue(text, "planet_http_in_flight_requests"), 1);  // this very request
  EXPECT_GE(MetricValue(text, "planet_cache_hits_total"), 1);
  EXPECT_GE(MetricValue(text, "planet_cache_misses_total"), 1);
  EXPECT_GE(MetricValue(text, "planet_cache_evictions_total"), 0);
  EXPECT_GT(MetricValue(text, "planet_cache_bytes"), 0);
  EXPECT_GE(MetricValue(text, "planet_cache_entries"), 1);
  EXPECT_GE(MetricValue(text, "planet_generations_total"), 1);
  EXPECT_GE(MetricValue(text, "planet_generation_queue_length"), 0);
  // Every generation is timed once; the cached tile's bytes are in send memory.
  EXPECT_EQ(MetricValue(text, "planet_generation_duration_seconds_count"),
            MetricValue(text, "planet_generations_total"));
  EXPECT_EQ(MetricValue(text, R"(planet_generation_duration_seconds_bucket{le="+Inf"})"),
            MetricValue(text, "planet_generations_total"));
  EXPECT_GT(MetricValue(text, "planet_generation_duration_seconds_sum"), 0);
  EXPECT_LE(MetricValue(text, R"(planet_generation_duration_seconds_bucket{le="0.0001"})"),
            MetricValue(text, R"(planet_generation_duration_seconds_bucket{le="1"})"));
  EXPECT_GT(MetricValue(text, R"(planet_send_memory_bytes{state="in_use"})"), 0);
  EXPECT_GE(MetricValue(text, "planet_send_memory_mapped_bytes"),
            MetricValue(text, R"(planet_send_memory_bytes{state="in_use"})"));
}

TEST_F(ApiTest, OneColdTileIsOneMissOneGenerationThenHits) {
  const auto metric = [&](const char* name) { return ScrapeMetric(port(), name); };
  const double misses = metric("planet_cache_misses_total");
  const double hits = metric("planet_cache_hits_total");
  const double generations = metric("planet_generations_total");
  ASSERT_EQ(Fetch(port(), "/v1/planets/16/tiles/L.glb?depth=3").result_int(), 200u);
  EXPECT_EQ(metric("planet_cache_misses_total"), misses + 1);
  EXPECT_EQ(metric("planet_generations_total"), generations + 1);
  ASSERT_EQ(Fetch(port(), "/v1/planets/16/tiles/L.glb?depth=3").result_int(), 200u);
  EXPECT_EQ(metric("planet_cache_hits_total"), hits + 1);
  EXPECT_EQ(metric("planet_generations_total"), generations + 1);
}

// A hit by its canonical target is answered before parsing (Api::Handle); a conditional request
// that does not match takes the full path: the two replies must be the same.
TEST_F(ApiTest, ACachedTileByItsCanonicalTargetIsTheReplyOfTheFullPath) {
  const Headers gzip = {{"Accept-Encoding", "gzip"}};
  const Headers unmatched = {{"If-None-Match", "\"0000000000000000\""}};
  Headers gzip_unmatched = gzip;
  gzip_unmatched.push_back(unmatched[0]);
  for (const char* spelled :
       {"/v1/planets/17/tiles/TL.glb?depth=3", "/v1/planets/17/tiles/TL.fpt?depth=4",
        "/v1/planets/17/tiles/TL.drc?roughness=0.6&depth=2&skirts=1"}) {
    const std::string target = CanonicalTileTarget(KeyOf(spelled));
    SCOPED_TRACE(target);
    ASSERT_EQ(Fetch(port(), target).result_int(), 200u);  // cached now
    // The gzip representation of an fpt tile is made after its first request that takes gzip.
    Fetch(port(), target, gzip);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    for (const auto& [fast_headers, full_headers] :
         {std::pair{Headers{}, unmatched}, std::pair{gzip, gzip_unmatched}}) {
      const double hits = ScrapeMetric(port(), "planet_cache_hits_total");
      const Response fast = Fetch(port(), target, fast_headers);
      EXPECT_EQ(ScrapeMetric(port(), "planet_cache_hits_total"), hits + 1);
      const Response full = Fetch(port(), target, full_headers);
      ASSERT_EQ(fast.result_int(), 200u);
      EXPECT_EQ(full.result_int(), 200u);
      EXPECT_EQ(fast.body(), full.body());
      std::vector<std::pair<std::string, std::string>> a, b;
      for (const auto& field : fast) a.emplace_back(field.name_string(), field.value());
      for (const auto& field : full) b.emplace_back(field.name_string(), field.value());
      EXPECT_EQ(a, b);
    }
  }
}

TEST_F(ApiTest, KeepAliveServesManyRequestsOnOneConnection) {
  Client client(port());
  ASSERT_TRUE(client.connected());
  for (int i = 0; i < 10; ++i) {
    const Response r = client.Get("/v1/planets/0/neighbors/" + std::string(1 + i % 5, 'L'));
    ASSERT_EQ(r.result_int(), 200u);
    EXPECT_TRUE(r.keep_alive());
  }
  const Response last = client.Get("/healthz", {{"Connection", "close"}});
  EXPECT_EQ(last.result_int(), 200u);
  EXPECT_FALSE(last.keep_alive());
  EXPECT_TRUE(client.WaitClosed(kIoTimeout));
}

TEST_F(ApiTest, Http10IsAnsweredAndClosed) {
  Client client(port());
  ASSERT_TRUE(client.SendRaw(RequestText("GET", "/healthz", {}, "1.0")) == beast::error_code());
  Response r;
  ASSERT_FALSE(client.Read(r));
  EXPECT_EQ(r.result_int(), 200u);
  EXPECT_EQ(r.version(), 10u);
  EXPECT_TRUE(client.WaitClosed(kIoTimeout));
}

TEST_F(ApiTest, RootWithoutAViewerIsALandingPage) {
  const Response r = Fetch(port(), "/");
  ASSERT_EQ(r.result_int(), 200u);
  EXPECT_EQ(HeaderOf(r, "Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(r.body().find("/v1/planets/0"), std::string::npos);
}

TEST(ServerStart, RefusesBadConfigurations) {
  auto running = StartServer();
  ASSERT_NE(running, nullptr);
  ServerConfig config = TestConfig();
  config.port = running->port();  // in use
  EXPECT_FALSE(Server::Start(config, QuietLogger()).ok());
  config = TestConfig();
  config.address = "not-an-address";
  EXPECT_FALSE(Server::Start(config, QuietLogger()).ok());
  config = TestConfig();
  config.port = 0;
  config.io_threads = 0;
  EXPECT_FALSE(Server::Start(config, QuietLogger()).ok());
  config.io_threads = 1;
  config.workers = 0;
  EXPECT_FALSE(Server::Start(config, QuietLogger()).ok());
  EXPECT_EQ(running->url(), "http://127.0.0.1:" + std::to_string(running->port()) + "/");
}

}  // namespace
}  // namespace planet::server::testing
