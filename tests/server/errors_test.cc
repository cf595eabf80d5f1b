// The error table over a real socket: bad paths, depths and parameters, unknown routes and
// methods, malformed requests, failed generations. Every error is JSON
// {"error": {"code", "message"}} and never repeats the offending input ("ZZQQ" below).
#include <gtest/gtest.h>

#include <atomic>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "planet/proto/formats.h"
#include "request.h"
#include "test_client.h"

namespace planet::server::testing {
namespace {

using Json = nlohmann::json;

// The whole response as text (status line, headers, body): ZZQQ must be nowhere in it.
std::string Serialized(const Response& r) {
  std::string out = std::to_string(r.result_int()) + "\n";
  for (const auto& field : r) {
    out += std::string(field.name_string()) + ": " + std::string(field.value()) + "\n";
  }
  return out + r.body();
}

// Checks the shape of an error response; returns its code.
std::string ExpectErrorShape(const Response& r) {
  EXPECT_EQ(HeaderOf(r, "Content-Type"), "application/json");
  EXPECT_EQ(HeaderOf(r, "Cache-Control"), "no-store");
  const Json j = Json::parse(r.body(), nullptr, /*allow_exceptions=*/false);
  EXPECT_TRUE(j.is_object() && j.size() == 1 && j.contains("error")) << r.body();
  if (!j.is_object() || !j.contains("error")) return {};
  const Json& e = j["error"];
  EXPECT_TRUE(e.is_object() && e.size() == 2) << r.body();
  EXPECT_TRUE(e["code"].is_string()) << r.body();
  EXPECT_TRUE(e["message"].is_string()) << r.body();
  EXPECT_FALSE(e["message"].get<std::string>().empty());
  EXPECT_EQ(Serialized(r).find("ZZQQ"), std::string::npos) << Serialized(r);
  return e["code"].is_string() ? e["code"].get<std::string>() : "";
}

class ErrorsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = StartServer();
    ASSERT_NE(server_, nullptr);
  }
  uint16_t port() const { return server_->port(); }
  std::unique_ptr<Server> server_;
};

TEST_F(ErrorsTest, BadTargetsAre400Or404WithAJsonError) {
  const std::string tiles = "/v1/planets/0/tiles/";
  const struct {
    std::string target;
    unsigned status;
    const char* code;
  } cases[] = {
      // Paths: other letters, lower case, percent-escapes, too long.
      {tiles + "ZZQQ.glb", 400, "invalid_argument"},
      {tiles + "CZZQQ.drc?depth=2", 400, "invalid_argument"},
      {tiles + "czzqq.glb", 400, "invalid_argument"},
      {tiles + "cc.glb", 400, "invalid_argument"},
      {tiles + "C%5AZZQQ.glb", 400, "invalid_argument"},
      {tiles + "%43.glb", 400, "invalid_argument"},
      {tiles + std::string(31, 'C') + ".glb?depth=0", 400, "out_of_range"},
      {tiles + std::string(1000, 'T') + ".fpt", 400, "out_of_range"},
      {tiles + ".glb", 400, "invalid_argument"},
      {tiles + "C.ZZQQ", 400, "invalid_argument"},
      {tiles + "ZZQQ", 400, "invalid_argument"},
      // Depths: negative, exponent, huge, beyond the maximum, past the level limit.
      {tiles + "C.glb?depth=-1", 400, "out_of_range"},
      {tiles + "C.glb?depth=1e3", 400, "invalid_argument"},
      {tiles + "C.glb?depth=99999999999999999999", 400, "invalid_argument"},
      {tiles + "C.glb?depth=9", 400, "out_of_range"},
      {tiles + "C.glb?depth=100", 400, "out_of_range"},
      {tiles + std::string(25, 'L') + ".glb?depth=6", 400, "out_of_range"},
      {tiles + std::string(30, 'L') + ".glb?depth=1", 400, "out_of_range"},
      {tiles + "root.glb?depth=0", 400, "invalid_argument"},
      {tiles + "C.glb?depth=ZZQQ", 400, "invalid_argument"},
      // Parameters: bad, out of range, unknown, repeated.
      {tiles + "C.glb?roughness=ZZQQ", 400, "invalid_argument"},
      {tiles + "C.glb?roughness=0", 400, "invalid_argument"},
      {tiles + "C.glb?roughness=1.5", 400, "invalid_argument"},
      {tiles + "C.glb?roughness=nan", 400, "invalid_argument"},
      {tiles + "C.glb?variance=0", 400, "invalid_argument"},
      {tiles + "C.glb?variance=1e400", 400, "invalid_argument"},
      {tiles + "C.glb?water=1.5", 400, "out_of_range"},
      {tiles + "C.glb?water=-1", 400, "out_of_range"},
      {tiles + "C.glb?water=ZZQQ", 400, "invalid_argument"},
      {tiles + "C.glb?skirts=ZZQQ", 400, "invalid_argument"},
      {tiles + "root.glb?skirts=1", 400, "invalid_argument"},
      {tiles + "C.glb?ZZQQ=1", 400, "invalid_argument"},
      {tiles + "C.glb?depth=2&depth=2", 400, "invalid_argument"},
      {tiles + "C.glb?ZZQQ", 400, "invalid_argument"},
      {"/v1/planets/0?roughness=ZZQQ", 400, "invalid_argument"},
      {"/v1/planets/0?depth=4", 400, "invalid_argument"},
      {"/v1/planets/ZZQQ", 400, "invalid_argument"},
      {"/v1/planets/-1", 400, "invalid_argument"},
      {"/v1/planets/99999999999999999999", 400, "invalid_argument"},
      {"/v1/planets/%30", 400, "invalid_argument"},
      {"/v1/planets/0/neighbors/ZZQQ", 400, "invalid_argument"},
      {"/v1/planets/0/neighbors/root", 400, "invalid_argument"},
      {"/healthz?ZZQQ=1", 400, "invalid_argument"},
      {"ZZQQ", 400, "invalid_argument"},
      {"http://127.0.0.1/v1/planets/ZZQQ", 400, "invalid_argument"},  // absolute form: its path
      // Unknown routes.
      {"/v1/ZZQQ", 404, "not_found"},
      {"/v1/planets", 404, "not_found"},
      {"/v1/planets/0/ZZQQ/C", 404, "not_found"},
      {tiles + "C.glb/ZZQQ", 404, "not_found"},
      {"/v2/planets/0", 404, "not_found"},
      {"/ZZQQ.html", 404, "not_found"},
  };
  Client client(port());  // all on one connection: errors do not close it
  for (const auto& c : cases) {
    SCOPED_TRACE(c.target.substr(0, 100));
    const Response r = client.Get(c.target);
    EXPECT_EQ(r.result_int(), c.status) << r.body();
    EXPECT_EQ(ExpectErrorShape(r), c.code);
    EXPECT_TRUE(r.keep_alive());
  }
}

TEST_F(ErrorsTest, OtherMethodsAre405) {
  Client client(port());
  for (const char* method : {"POST", "PUT", "DELETE", "PATCH", "CONNECT", "TRACE", "ZZQQ"}) {
    SCOPED_TRACE(method);
    const Response r = client.Request(method, "/v1/planets/0/tiles/C.glb?depth=2");
    EXPECT_EQ(r.result_int(), 405u);
    EXPECT_EQ(ExpectErrorShape(r), "method_not_allowed");
    EXPECT_EQ(HeaderOf(r, "Allow"), "GET, HEAD, OPTIONS");
  }
  EXPECT_EQ(server_->tiles().generations(), 0u);
}

TEST_F(ErrorsTest, MalformedRequestsAre400AndClose) {
  for (const std::string& raw : {
           std::string("ZZQQ\r\n\r\n"),
           std::string("GET /healthz ZZQQ/1.1\r\n\r\n"),
           std::string("GET /healthz HTTP/1.1\r\nZZQQ\r\n\r\n"),
           std::string("GET /healthz HTTP/1.1\r\nHost: a\r\nContent-Length: ZZQQ\r\n\r\n"),
           std::string("GET /healthz HTTP/1.1\r\nHo st: ZZQQ\r\n\r\n"),
           std::string("GET /heal\x01thz HTTP/1.1\r\n\r\n"),
       }) {
    SCOPED_TRACE(raw);
    Client client(port());
    ASSERT_FALSE(client.SendRaw(raw));
    Response r;
    ASSERT_FALSE(client.Read(r));
    EXPECT_EQ(r.result_int(), 400u);
    EXPECT_EQ(ExpectErrorShape(r), "bad_request");
    EXPECT_FALSE(r.keep_alive());
    EXPECT_TRUE(client.WaitClosed(kIoTimeout));
  }
}

TEST_F(ErrorsTest, AFailedGenerationAnswers500ToEveryWaiterAndIsNotCached) {
  const char* target = "/v1/planets/31/tiles/LC.glb?depth=5";
  constexpr int kClients = 8;
  std::atomic<int> calls{0};
  server_->tiles().SetGenerationHookForTesting([&](const TileKey&) {
    calls.fetch_add(1);
    // Hold the generation until every client is waiting for it.
    for (int i = 0; i < 1000 && server_->tiles().cache_stats().misses < kClients; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the last one joins the flight
    throw std::runtime_error("simulated generation failure");
  });
  std::vector<Response> responses(kClients);
  std::vector<std::thread> threads;
  for (int i = 0; i < kClients; ++i) {
    threads.emplace_back([&, i] { responses[static_cast<size_t>(i)] = Fetch(port(), target); });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(calls.load(), 1);
  for (const Response& r : responses) {
    EXPECT_EQ(r.result_int(), 500u);
    EXPECT_EQ(ExpectErrorShape(r), "internal");
    EXPECT_EQ(r.body().find("simulated"), std::string::npos);  // no internals either
  }
  EXPECT_EQ(server_->tiles().generations(), 0u);
  EXPECT_EQ(server_->tiles().cache_stats().entries, 0u);

  // Not cached: the next request generates again, and this time succeeds.
  server_->tiles().SetGenerationHookForTesting(nullptr);
  const Response ok = Fetch(port(), target);
  ASSERT_EQ(ok.result_int(), 200u);
  EXPECT_EQ(server_->tiles().generations(), 1u);
  auto decoded = proto::Decode(ok.body());
  EXPECT_TRUE(decoded.ok());
  EXPECT_GE(ScrapeMetric(port(), R"(planet_http_requests_total{route="tile",status="500"})"),
            kClients);
}

TEST_F(ErrorsTest, RunningOutOfMemoryIsA503WithRetryAfter) {
  server_->tiles().SetGenerationHookForTesting([](const TileKey&) { throw std::bad_alloc(); });
  const Response r = Fetch(port(), "/v1/planets/32/tiles/C.fpt?depth=2");
  EXPECT_EQ(r.result_int(), 503u);
  EXPECT_EQ(ExpectErrorShape(r), "unavailable");
  EXPECT_FALSE(HeaderOf(r, "Retry-After").empty());
  server_->tiles().SetGenerationHookForTesting(nullptr);
  EXPECT_EQ(Fetch(port(), "/v1/planets/32/tiles/C.fpt?depth=2").result_int(), 200u);
}

}  // namespace
}  // namespace planet::server::testing
