// HTTP/1.1 message framing as RFC 9112 asks of a server, over a real socket: transfer codings
// other than a final chunked, the Host header, absolute-form targets; and what the metrics count
// of connections that end with no request (abandoned, timed out).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "test_client.h"

namespace planet::server::testing {
namespace {

std::string ErrorCode(const Response& r) {
  const nlohmann::json j = nlohmann::json::parse(r.body(), nullptr, false);
  return j.is_object() && j.contains("error") ? j["error"].value("code", "") : "(no error)";
}

class HttpConformanceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = StartServer(config_);
    ASSERT_NE(server_, nullptr);
  }
  uint16_t port() const { return server_->port(); }
  Response OneAnswerThenClosed(const std::string& raw) { return RawThenClosed(port(), raw); }
  ServerConfig config_ = TestConfig();
  std::unique_ptr<Server> server_;
};

TEST_F(HttpConformanceTest, ATransferCodingOtherThanAFinalChunkedIs400AndCloses) {
  const std::string smuggled = RequestText("GET", "/metrics");
  for (const char* coding : {"xchunked", "gzip", "chunked, gzip", "identity"}) {
    SCOPED_TRACE(coding);
    const Response r = OneAnswerThenClosed(
        RequestText("GET", "/healthz", {{"Transfer-Encoding", coding}}) + smuggled);
    EXPECT_EQ(r.result_int(), 400u);
    EXPECT_EQ(ErrorCode(r), "bad_request");
  }
}

TEST_F(HttpConformanceTest, Http11WithoutOneHostIs400) {
  const Response none = OneAnswerThenClosed("GET /healthz HTTP/1.1\r\n\r\n");
  EXPECT_EQ(none.result_int(), 400u);
  EXPECT_EQ(ErrorCode(none), "bad_request");
  const Response two = OneAnswerThenClosed(RequestText("GET", "/healthz", {{"Host", "b"}}));
  EXPECT_EQ(two.result_int(), 400u);
  // HTTP/1.0 may leave Host out.
  Client client(port());
  ASSERT_FALSE(client.SendRaw("GET /healthz HTTP/1.0\r\n\r\n"));
  Response r;
  ASSERT_FALSE(client.Read(r));
  EXPECT_EQ(r.result_int(), 200u);
}

TEST_F(HttpConformanceTest, AbsoluteFormTargetsAreServedAsTheirPath) {
  Client client(port());
  EXPECT_EQ(client.Get("http://127.0.0.1/healthz").result_int(), 200u);
  EXPECT_EQ(client.Get("HTTP://planet.example:8080/v1/planets/3").result_int(), 200u);
  const Response absolute = client.Get("https://x/v1/planets/0/tiles/CT.fpt?depth=2");
  const Response origin = client.Get("/v1/planets/0/tiles/CT.fpt?depth=2");
  EXPECT_EQ(absolute.result_int(), 200u);
  EXPECT_EQ(HeaderOf(absolute, "ETag"), HeaderOf(origin, "ETag"));
  EXPECT_EQ(absolute.body(), origin.body());
  EXPECT_EQ(client.Get("http://127.0.0.1").result_int(), client.Get("/").result_int());
  // Still the same API: a bad path is the error its origin form would be.
  EXPECT_EQ(client.Get("http://127.0.0.1/v1/planets/x").result_int(),
            client.Get("/v1/planets/x").result_int());
  const Response no_host = OneAnswerThenClosed(RequestText("GET", "http:///healthz"));
  EXPECT_EQ(no_host.result_int(), 400u);
}

TEST_F(HttpConformanceTest, ConnectionsEndedWithoutARequestAreNotCountedAsReplies) {
  {
    Client client(port());
    ASSERT_FALSE(client.SendRaw("GET /healthz HTTP/1.1\r\nHost: 12"));  // and goes away
  }
  const std::string abandoned = "planet_http_connections_closed_total{reason=\"abandoned\"}";
  double count = 0;
  for (int i = 0; i < 200 && count < 1; ++i) {
    std::this_thread::sleep_for(milliseconds(20));
    count = ScrapeMetric(port(), abandoned);
  }
  EXPECT_EQ(count, 1.0);
  const std::string text = Fetch(port(), "/metrics").body();
  EXPECT_EQ(text.find("route=\"invalid\",status=\"400\""), std::string::npos) << text;
  EXPECT_GE(MetricValue(text, "planet_http_connections"), 1.0);  // this scrape's
}

}  // namespace
}  // namespace planet::server::testing
