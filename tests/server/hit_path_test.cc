// The session's hit path (a simple request for a cached tile, answered without Beast's parser)
// against Beast's path: byte for byte the same replies, in order among pipelined requests of both
// kinds, whole when the request comes a byte at a time, and counted in /metrics as the same
// route and status.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "http_session.h"
#include "test_client.h"

namespace planet::server::testing {
namespace {

class HitPathTest : public SharedServerTest<HitPathTest> {};

// A header the hit path refuses (a byte above 0x7E, simple_request.h) and the API ignores: the
// same request then takes Beast's path.
const std::pair<std::string, std::string> kBeastPath = {"X-Beast-Path", "\xe9"};

// All the bytes that come back for `raw` on a fresh connection whose sending side is then shut.
std::string Exchange(uint16_t port, const std::string& raw) {
  Client client(port);
  EXPECT_TRUE(client.connected());
  EXPECT_FALSE(client.SendRaw(raw));
  client.ShutdownSend();
  std::string received;
  EXPECT_TRUE(client.WaitClosed(kIoTimeout, &received));
  return received;
}

// Cached tiles: fpt (with a gzip representation) of two sizes, one small enough to be copied and
// one whose keep-alive replies go whole by reference (kWholeReplyMinBytes), and a glb whose body
// goes by reference behind a copied head (kFileWriteMinBytes), both through a pipe
// (splice_pipes.h).
std::vector<std::string> CachedTargets(uint16_t port) {
  const std::vector<std::string> targets = {"/v1/planets/21/tiles/CL.fpt?depth=4",
                                            "/v1/planets/21/tiles/CL.fpt?depth=8",
                                            "/v1/planets/21/tiles/CL.glb?depth=7"};
  for (const auto& target : targets) {
    EXPECT_EQ(Fetch(port, target).result_int(), 200u);
    Fetch(port, target, {{"Accept-Encoding", "gzip"}});  // makes the gzip representation
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  return targets;
}

TEST_F(HitPathTest, RepliesAreByteForByteBeastsPaths) {
  const auto targets = CachedTargets(port());
  EXPECT_LT(Fetch(port(), targets[0]).body().size(), kWholeReplyMinBytes);
  EXPECT_GE(Fetch(port(), targets[1]).body().size(), kWholeReplyMinBytes);
  EXPECT_LT(Fetch(port(), targets[1]).body().size(), kFileWriteMinBytes);
  EXPECT_GE(Fetch(port(), targets[2]).body().size(), kFileWriteMinBytes);
  const std::vector<Headers> variants = {
      {},
      {{"Connection", "close"}},
      {{"Connection", "keep-alive"}},
      {{"Accept-Encoding", "gzip, deflate"}},
      {{"Accept-Encoding", "br"}, {"Origin", "https://example.com"}, {"User-Agent", "t"}},
  };
  int compared = 0;
  for (const auto& target : targets) {
    for (const char* method : {"GET", "HEAD"}) {
      for (const char* version : {"1.1", "1.0"}) {
        for (const Headers& headers : variants) {
          Headers beast_headers = headers;
          beast_headers.push_back(kBeastPath);
          const std::string hit = Exchange(port(), RequestText(method, target, headers, version));
          const std::string full =
              Exchange(port(), RequestText(method, target, beast_headers, version));
          SCOPED_TRACE(::testing::Message() << method << " " << target << " HTTP/" << version
                                            << " with " << headers.size() << " headers");
          ASSERT_EQ(hit.substr(0, 15), "HTTP/" + std::string(version) + " 200 OK");
          EXPECT_EQ(hit, full);
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 60);
}

TEST_F(HitPathTest, PipelinedHitsAndOtherRequestsAreAnsweredInOrder) {
  const auto targets = CachedTargets(port());
  const std::vector<std::pair<std::string, std::string>> requests = {
      {"GET", targets[0]},  {"GET", targets[1]},  {"GET", "/healthz"},
      {"HEAD", targets[1]}, {"GET", targets[0]},  {"GET", "/v1/planets/21/neighbors/CL"},
      {"GET", targets[1]},  {"HEAD", targets[0]}, {"GET", targets[2]},
      {"GET", targets[2]},  {"HEAD", targets[2]}, {"GET", targets[0]},
  };
  std::string pipelined, one_by_one;
  for (const auto& [method, target] : requests) {
    pipelined += RequestText(method, target);
    one_by_one += Exchange(port(), RequestText(method, target, {{"Connection", "close"}}));
  }
  // The replies of requests sent one by one, with close, less their Connection: close.
  std::string expected = one_by_one;
  for (size_t at; (at = expected.find("Connection: close\r\n")) != std::string::npos;) {
    expected.erase(at, std::string_view("Connection: close\r\n").size());
  }
  EXPECT_EQ(Exchange(port(), pipelined), expected);
}

TEST_F(HitPathTest, ARequestSentAByteAtATimeIsAnswered) {
  const auto targets = CachedTargets(port());
  const std::string request = RequestText("GET", targets[0], {{"Connection", "close"}});
  const std::string expected = Exchange(port(), request);
  Client client(port());
  for (char c : request) {
    ASSERT_FALSE(client.SendRaw(std::string(1, c)));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::string received;
  EXPECT_TRUE(client.WaitClosed(kIoTimeout, &received));
  EXPECT_EQ(received, expected);
}

TEST_F(HitPathTest, HitsAreCountedAsTileRequestsInTheMetrics) {
  const auto targets = CachedTargets(port());
  const std::string requests_series = R"(planet_http_requests_total{route="tile",status="200"})";
  const std::string latency_series = R"(planet_http_request_duration_seconds_count{route="tile"})";
  const std::string bucket_series =
      R"(planet_http_request_duration_seconds_bucket{route="tile",le="+Inf"})";
  const double requests = ScrapeMetric(port(), requests_series);
  const double latency = ScrapeMetric(port(), latency_series);
  const double hits = ScrapeMetric(port(), "planet_cache_hits_total");
  std::string pipelined;
  for (int i = 0; i < 10; ++i) pipelined += RequestText(i % 2 ? "HEAD" : "GET", targets[i % 2]);
  Exchange(port(), pipelined);
  EXPECT_EQ(ScrapeMetric(port(), requests_series), requests + 10);
  EXPECT_EQ(ScrapeMetric(port(), latency_series), latency + 10);
  EXPECT_EQ(ScrapeMetric(port(), bucket_series), latency + 10);
  EXPECT_EQ(ScrapeMetric(port(), "planet_cache_hits_total"), hits + 10);
}

}  // namespace
}  // namespace planet::server::testing
