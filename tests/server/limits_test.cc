// Limits over a real socket: header and target sizes, bodies, slow and idle clients, the
// connection cap, pipelining, and a full generation queue.
#include <gtest/gtest.h>

#include <atomic>
#include <nlohmann/json.hpp>
#include <thread>

#include "generation_gate.h"
#include "http_session.h"
#include "test_client.h"

namespace planet::server::testing {
namespace {

using Json = nlohmann::json;

std::string ErrorCode(const Response& r) {
  const Json j = Json::parse(r.body(), nullptr, false);
  if (!j.is_object() || !j.contains("error")) return "(not a JSON error: " + r.body() + ")";
  EXPECT_EQ(r.body().find("ZZQQ"), std::string::npos);
  return j["error"]["code"].get<std::string>();
}

class LimitsTest : public ::testing::Test {
 protected:
  void Start() {
    server_ = StartServer(config_);
    ASSERT_NE(server_, nullptr);
  }
  uint16_t port() const { return server_->port(); }
  Response RawThenClosed(const std::string& raw) { return testing::RawThenClosed(port(), raw); }
  ServerConfig config_ = TestConfig();
  std::unique_ptr<Server> server_;
};

TEST_F(LimitsTest, OversizedHeadersAre431) {
  Start();
  const Response big =
      RawThenClosed(RequestText("GET", "/healthz", {{"X-Junk", "ZZQQ" + std::string(20000, 'a')}}));
  EXPECT_EQ(big.result_int(), 431u);
  EXPECT_EQ(ErrorCode(big), "headers_too_large");
  Headers many;
  for (int i = 0; i < 800; ++i) many.emplace_back("X-ZZQQ-" + std::to_string(i), "0123456789");
  const Response lots = RawThenClosed(RequestText("GET", "/healthz", many));
  EXPECT_EQ(lots.result_int(), 431u);
  // Just under the limit is fine.
  EXPECT_EQ(Fetch(port(), "/healthz", {{"X-Junk", std::string(15000, 'a')}}).result_int(), 200u);
}

TEST_F(LimitsTest, OverlongTargetsAre414) {
  Start();
  std::string target = "/v1/planets/0/tiles/C.glb?depth=2&x=";
  while (target.size() <= config_.max_target_bytes) target += "ZZQQ";
  const Response r = RawThenClosed(RequestText("GET", target));
  EXPECT_EQ(r.result_int(), 414u);
  EXPECT_EQ(ErrorCode(r), "uri_too_long");
  const Response path = RawThenClosed(RequestText("GET", "/" + std::string(3000, 'C')));
  EXPECT_EQ(path.result_int(), 414u);
}

TEST_F(LimitsTest, RequestsWithABodyAreRefused) {
  Start();
  for (const std::string& raw :
       {RequestText("GET", "/healthz", {{"Content-Length", "9"}}) + "ZZQQ=ZZQQ",
        RequestText("GET", "/healthz", {{"Content-Length", "100000000"}}),
        RequestText("GET", "/healthz", {{"Transfer-Encoding", "chunked"}}) + "0\r\n\r\n",
        RequestText("GET", "/healthz", {{"Transfer-Encoding", "chunked"}}) +
            "4\r\nZZQQ\r\n0\r\n\r\n"}) {
    SCOPED_TRACE(raw);
    const Response r = RawThenClosed(raw);
    EXPECT_EQ(r.result_int(), 413u);
    EXPECT_EQ(ErrorCode(r), "body_not_allowed");
  }
  // An empty body is no body.
  EXPECT_EQ(Fetch(port(), "/healthz", {{"Content-Length", "0"}}).result_int(), 200u);
}

TEST_F(LimitsTest, ABodyWithAMethodNotServedIs405WithAllow) {
  Start();
  for (const std::string& raw :
       {RequestText("POST", "/v1/planets/0", {{"Content-Length", "4"}}) + "ZZQQ",
        RequestText("PUT", "/healthz", {{"Content-Length", "100000000"}}),
        RequestText("POST", "/healthz", {{"Transfer-Encoding", "chunked"}}) + "0\r\n\r\n"}) {
    SCOPED_TRACE(raw);
    const Response r = RawThenClosed(raw);
    EXPECT_EQ(r.result_int(), 405u);
    EXPECT_EQ(ErrorCode(r), "method_not_allowed");
    EXPECT_EQ(HeaderOf(r, "Allow"), "GET, HEAD, OPTIONS");
  }
}

TEST_F(LimitsTest, ClientsTooSlowToSendTheirHeadersAreDropped) {
  config_.header_timeout = milliseconds(300);
  Start();
  {  // Connects and says nothing.
    Client client(port());
    std::string received;
    EXPECT_TRUE(client.WaitClosed(milliseconds(10000), &received));
    EXPECT_EQ(received, "");
  }
  {  // Half a request, then nothing.
    Client client(port());
    ASSERT_FALSE(client.SendRaw("GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n"));
    std::string received;
    EXPECT_TRUE(client.WaitClosed(milliseconds(10000), &received));
    EXPECT_EQ(received, "");
  }
  {  // Slow loris: a byte every 100 ms would take seconds; the server stops listening first.
    Client client(port());
    const std::string request = RequestText("GET", "/healthz", {{"X-Padding", "0123456789"}});
    for (char c : request) {
      if (client.SendRaw(std::string_view(&c, 1))) break;
      std::this_thread::sleep_for(milliseconds(100));
    }
    std::string received;
    EXPECT_TRUE(client.WaitClosed(milliseconds(10000), &received));
    EXPECT_EQ(received.find("200 OK"), std::string::npos) << received;
  }
  EXPECT_EQ(Fetch(port(), "/healthz").result_int(), 200u);  // the server itself is fine
}

TEST_F(LimitsTest, IdleKeepAliveConnectionsAreClosedAfterTheIdleTimeout) {
  config_.header_timeout = milliseconds(60000);
  config_.idle_timeout = milliseconds(300);
  Start();
  Client client(port());
  ASSERT_EQ(client.Get("/healthz").result_int(), 200u);
  std::string received;
  EXPECT_TRUE(client.WaitClosed(milliseconds(10000), &received));  // long before 60 s
  EXPECT_EQ(received, "");
}

// Cached tiles from 64 KiB are written by reference (file_write.h), outside beast::tcp_stream's
// timeout: the session's own write deadline must drop a client that stops reading.
TEST_F(LimitsTest, AClientThatStopsReadingLargeCachedTilesIsDroppedAfterTheIdleTimeout) {
  config_.idle_timeout = milliseconds(300);
  config_.max_pipeline = 64;  // 64 replies of 320 KB: more than the socket buffers hold
  Start();
  const std::string target = "/v1/planets/0/tiles/CTR.glb?depth=8";
  const Response warm = Fetch(port(), target);  // now cached: the next replies are from the file
  ASSERT_EQ(warm.result_int(), 200u);
  ASSERT_GE(warm.body().size(), kFileWriteMinBytes);
  net::io_context ioc;
  tcp::socket socket(ioc);
  socket.open(tcp::v4());
  socket.set_option(net::socket_base::receive_buffer_size(4096));  // the client barely reads
  socket.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port()));
  std::string batch;
  for (size_t i = 0; i < config_.max_pipeline; ++i) batch += RequestText("GET", target);
  net::write(socket, net::buffer(batch));
  std::this_thread::sleep_for(milliseconds(2000));  // many idle timeouts without reading
  std::string received;
  boost::system::error_code ec;
  char chunk[65536];
  while (!ec) received.append(chunk, socket.read_some(net::buffer(chunk), ec));
  EXPECT_TRUE(ec == net::error::eof || ec == net::error::connection_reset) << ec.message();
  EXPECT_LT(received.size(), config_.max_pipeline * warm.body().size());  // abandoned midway
  EXPECT_EQ(Fetch(port(), target).body(), warm.body());                   // the server is fine
}

// A peer gone mid-write (file_write.h: a reset while the write waits for room, then EPIPE or
// ECONNRESET, and SIGPIPE where sendfile raises it) ends that connection only.
TEST_F(LimitsTest, ClientsThatLeaveDuringLargeCachedTilesDoNotStopTheServer) {
  Start();
  const std::string target = "/v1/planets/0/tiles/CTR.glb?depth=8";
  const Response warm = Fetch(port(), target);
  ASSERT_EQ(warm.result_int(), 200u);
  for (int i = 0; i < 20; ++i) {
    net::io_context ioc;
    tcp::socket socket(ioc);
    socket.open(tcp::v4());
    socket.set_option(net::socket_base::receive_buffer_size(4096));
    socket.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port()));
    // Two requests: the session reads ahead for a third, and that read takes the reset's
    // ECONNRESET, so the write that follows meets EPIPE.
    net::write(socket, net::buffer(RequestText("GET", target) + RequestText("GET", target)));
    char chunk[1000];
    boost::system::error_code ec;
    socket.read_some(net::buffer(chunk), ec);              // the first reply has begun
    std::this_thread::sleep_for(milliseconds(50));         // the server waits for room to write
    socket.set_option(net::socket_base::linger(true, 0));  // then a reset, mid-reply
    socket.close();
  }
  EXPECT_EQ(Fetch(port(), target).body(), warm.body());
}

TEST_F(LimitsTest, KeptAliveConnectionsGetTheIdleTimeoutNotTheHeaderTimeout) {
  config_.header_timeout = milliseconds(300);
  config_.idle_timeout = milliseconds(60000);
  Start();
  Client client(port());
  ASSERT_EQ(client.Get("/healthz").result_int(), 200u);
  std::this_thread::sleep_for(milliseconds(1500));  // idle, well past the header timeout
  EXPECT_EQ(client.Get("/healthz").result_int(), 200u);
}

TEST_F(LimitsTest, ASlowGenerationIsNotASlowClient) {
  config_.header_timeout = milliseconds(300);
  config_.idle_timeout = milliseconds(300);
  config_.workers = 1;
  Start();
  server_->tiles().SetGenerationHookForTesting(
      [](const TileKey&) { std::this_thread::sleep_for(milliseconds(1200)); });
  Client client(port());
  ASSERT_FALSE(client.SendRaw(RequestText("GET", "/v1/planets/41/tiles/C.glb?depth=2") +
                              RequestText("GET", "/v1/planets/41/tiles/L.glb?depth=2")));
  for (const char* path : {"C", "L"}) {
    Response r;
    ASSERT_FALSE(client.Read(r)) << "dropped while its tile " << path << " was generating";
    EXPECT_EQ(r.result_int(), 200u);
    EXPECT_EQ(HeaderOf(r, "X-Planet-Path"), path);
  }
  EXPECT_TRUE(client.WaitClosed(milliseconds(10000)));  // then idle: closed
}

TEST_F(LimitsTest, AHalfClosedClientStillGetsItsAnswer) {
  Start();
  Client client(port());
  ASSERT_FALSE(client.SendRaw(RequestText("GET", "/v1/planets/45/tiles/T.fpt?depth=3")));
  client.ShutdownSend();  // like `printf 'GET ...' | nc -N`
  Response r;
  ASSERT_FALSE(client.Read(r));
  EXPECT_EQ(r.result_int(), 200u);
  EXPECT_FALSE(r.keep_alive());
  EXPECT_TRUE(client.WaitClosed(kIoTimeout));
}

TEST_F(LimitsTest, AtTheLimitANewConnectionTakesTheSlotOfTheOneWaitingLongest) {
  config_.max_connections = 3;
  config_.header_timeout = milliseconds(60000);  // no timeout closes one here, even shortened
  Start();
  Client kept(port());  // kept alive between requests: reclaimed last
  ASSERT_EQ(kept.Get("/healthz").result_int(), 200u);
  Client silent(port());  // never says anything
  ASSERT_TRUE(silent.connected());
  // The server's threads may take two connections made at once in either order: the line of
  // waiting connections is the order they began to wait in, so let the silent one begin first.
  std::this_thread::sleep_for(milliseconds(300));
  Client slow(port());  // half a request
  ASSERT_FALSE(slow.SendRaw("GET /healthz HTTP/1.1\r\n"));
  std::this_thread::sleep_for(milliseconds(1000));  // accepted and waiting, in this order
  // The slots are full; each newcomer is served in the slot of the connection waiting longest:
  // the silent one, then the slow one, then (no new one left) the oldest kept-alive one.
  std::string received;
  Client a(port());
  EXPECT_EQ(a.Get("/healthz").result_int(), 200u);
  EXPECT_TRUE(silent.WaitClosed(kIoTimeout, &received));
  EXPECT_EQ(received, "");
  Client b(port());
  EXPECT_EQ(b.Get("/healthz").result_int(), 200u);
  EXPECT_TRUE(slow.WaitClosed(kIoTimeout, &received));
  EXPECT_EQ(received, "");  // no answer for half a request
  Client c(port());
  EXPECT_EQ(c.Get("/healthz").result_int(), 200u);
  EXPECT_TRUE(kept.WaitClosed(kIoTimeout, &received));
  EXPECT_EQ(received, "");
  EXPECT_EQ(a.Get("/healthz").result_int(), 200u);  // the younger kept-alive ones stay
  EXPECT_EQ(b.Get("/healthz").result_int(), 200u);
  EXPECT_GE(ScrapeMetric(port(), "planet_http_connections_closed_total{reason=\"reclaimed\"}"),
            3.0);
}

TEST_F(LimitsTest, ConnectionsBeyondTheMaximumGet503WhenEveryOneIsBusy) {
  config_.max_connections = 2;
  config_.workers = 2;  // both generations reach the gate: both requests have surely been read
  Start();
  GenerationGate gate(*server_);
  Client first(port()), second(port());  // both waiting for a tile: not reclaimable
  ASSERT_FALSE(first.Send("GET", "/v1/planets/0/tiles/C.fpt?depth=2"));
  ASSERT_FALSE(second.Send("GET", "/v1/planets/0/tiles/L.fpt?depth=2"));
  ASSERT_TRUE(gate.WaitEntered(2));
  for (int i = 0; i < 3; ++i) {
    Client third(port());
    ASSERT_TRUE(third.connected());
    ASSERT_FALSE(third.Send("GET", "/healthz"));
    Response r;
    ASSERT_FALSE(third.Read(r));
    EXPECT_EQ(r.result_int(), 503u);
    EXPECT_EQ(ErrorCode(r), "unavailable");
    EXPECT_FALSE(HeaderOf(r, "Retry-After").empty());
    EXPECT_FALSE(r.keep_alive());
    EXPECT_TRUE(third.WaitClosed(kIoTimeout));
  }
  gate.Open();
  for (Client* client : {&first, &second}) {  // those in are still served
    Response r;
    ASSERT_FALSE(client->Read(r));
    EXPECT_EQ(r.result_int(), 200u);
  }
  EXPECT_EQ(Fetch(port(), "/healthz").result_int(), 200u);  // idle now: room again
}

TEST_F(LimitsTest, PipelinedRequestsAreAllAnsweredInOrder) {
  Start();
  ASSERT_GT(20u, config_.max_pipeline);
  std::string batch;
  std::vector<std::string> expected;
  for (int i = 0; i < 20; ++i) {
    std::string target, tag;
    if (i == 0 || i == 9) {  // cold tiles answer later than what follows them
      tag = i == 0 ? "CCC" : "TTT";
      target = "/v1/planets/42/tiles/" + tag + ".fpt?depth=7";
    } else if (i == 13) {
      target = "/v1/planets/ZZQQ";
      tag = "error";
    } else {
      tag = std::string(static_cast<size_t>(i), 'L');
      target = "/v1/planets/0/neighbors/" + tag;
    }
    batch += RequestText("GET", target);
    expected.push_back(tag);
  }
  Client client(port());
  ASSERT_FALSE(client.SendRaw(batch));
  for (const std::string& tag : expected) {
    SCOPED_TRACE(tag);
    Response r;
    ASSERT_FALSE(client.Read(r));
    if (tag == "error") {
      EXPECT_EQ(r.result_int(), 400u);
    } else if (tag.size() == 3 && tag[0] != 'L') {
      EXPECT_EQ(r.result_int(), 200u);
      EXPECT_EQ(HeaderOf(r, "X-Planet-Path"), tag);
    } else {
      ASSERT_EQ(r.result_int(), 200u);
      EXPECT_EQ(Json::parse(r.body())["path"], tag);
    }
  }
  EXPECT_EQ(client.Get("/healthz").result_int(), 200u);
}

TEST_F(LimitsTest, PipeliningIsBoundedPerConnection) {
  config_.max_pipeline = 4;
  Start();
  std::atomic<bool> release{false};
  server_->tiles().SetGenerationHookForTesting([&](const TileKey&) {
    for (int i = 0; i < 2000 && !release.load(); ++i) std::this_thread::sleep_for(milliseconds(5));
  });
  std::string batch = RequestText("GET", "/v1/planets/44/tiles/C.glb?depth=2");
  for (int i = 0; i < 19; ++i) batch += RequestText("GET", "/healthz");
  Client client(port());
  ASSERT_FALSE(client.SendRaw(batch));
  // The server reads ahead while the first reply is pending, but no more than max_pipeline.
  const auto in_flight = [&] { return ScrapeMetric(port(), "planet_http_in_flight_requests") - 1; };
  for (int i = 0; i < 1000 && in_flight() < 4; ++i) std::this_thread::sleep_for(milliseconds(5));
  std::this_thread::sleep_for(milliseconds(200));
  EXPECT_EQ(in_flight(), 4);
  release = true;
  for (int i = 0; i < 20; ++i) {
    Response r;
    ASSERT_FALSE(client.Read(r)) << i;
    EXPECT_EQ(r.result_int(), 200u);
    EXPECT_EQ(r.count("X-Planet-Path"), i == 0 ? 1u : 0u);
  }
}

TEST_F(LimitsTest, PipeliningStopsAtConnectionClose) {
  Start();
  const std::string batch = RequestText("GET", "/healthz") + RequestText("GET", "/healthz") +
                            RequestText("GET", "/healthz", {{"Connection", "close"}}) +
                            RequestText("GET", "/healthz") + RequestText("GET", "/healthz");
  Client client(port());
  ASSERT_FALSE(client.SendRaw(batch));
  for (int i = 0; i < 3; ++i) {
    Response r;
    ASSERT_FALSE(client.Read(r));
    EXPECT_EQ(r.result_int(), 200u);
    EXPECT_EQ(r.keep_alive(), i < 2);
  }
  std::string rest;
  EXPECT_TRUE(client.WaitClosed(kIoTimeout, &rest));
  EXPECT_EQ(rest, "");
}

TEST_F(LimitsTest, AFullGenerationQueueIs503WithRetryAfter) {
  config_.workers = 1;
  config_.max_queued_generations = 1;
  Start();
  std::atomic<bool> release{false};
  server_->tiles().SetGenerationHookForTesting([&](const TileKey&) {
    for (int i = 0; i < 2000 && !release.load(); ++i) std::this_thread::sleep_for(milliseconds(5));
  });
  constexpr int kTiles = 5;  // one generating, one queued, the rest refused
  std::vector<Response> responses(kTiles);
  std::atomic<int> done{0};
  std::vector<std::thread> threads;
  for (int i = 0; i < kTiles; ++i) {
    threads.emplace_back([&, i] {
      const std::string path(static_cast<size_t>(i + 1), 'R');
      responses[static_cast<size_t>(i)] =
          Fetch(port(), "/v1/planets/43/tiles/" + path + ".glb?depth=6");
      done.fetch_add(1);
    });
  }
  for (int i = 0; i < 4000 && done.load() < kTiles - 2; ++i)
    std::this_thread::sleep_for(milliseconds(5));
  release = true;
  for (std::thread& t : threads) t.join();
  int ok = 0, refused = 0;
  for (const Response& r : responses) {
    if (r.result_int() == 200) ++ok;
    if (r.result_int() == 503) {
      ++refused;
      EXPECT_EQ(ErrorCode(r), "unavailable");
      EXPECT_EQ(HeaderOf(r, "Retry-After"), "1");
      EXPECT_EQ(HeaderOf(r, "Cache-Control"), "no-store");
    }
  }
  EXPECT_EQ(ok + refused, kTiles);
  EXPECT_GE(refused, kTiles - 2);
  EXPECT_GE(ok, 1);
  // A refusal is not remembered: asked again, each tile is served.
  server_->tiles().SetGenerationHookForTesting(nullptr);
  for (int i = 0; i < kTiles; ++i) {
    const std::string path(static_cast<size_t>(i + 1), 'R');
    EXPECT_EQ(Fetch(port(), "/v1/planets/43/tiles/" + path + ".glb?depth=6").result_int(), 200u);
  }
}

}  // namespace
}  // namespace planet::server::testing
