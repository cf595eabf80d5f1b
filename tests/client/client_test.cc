// Client against a real planet-server: every drawn cut of a flight is a complete restricted
// cover, the flight's tiles arrive, the stream falls back to HTTP when the upgrade is refused.
#include "planet/client/client.h"

#include <gtest/gtest.h>

#include <unordered_set>

#include "planet/client/flight.h"
#include "server_fixture.h"

namespace planet::client {
namespace {

using namespace testing;  // NOLINT

ClientOptions SmallClient(const server::Server& server, TransportKind transport) {
  ClientOptions options;
  options.server = UrlOf(server);
  options.transport = transport;
  options.lod.tile_depth = 4;
  options.lod.max_nodes = 160;
  return options;
}

// Flies the default orbit compressed into `frames` updates, 5 ms apart, then holds the last
// camera until every wanted tile has arrived. Every drawn cut must be crack-free.
void FlyAndCheck(Client& client, int frames) {
  const FlightPath path = FlightPath::DefaultOrbit(1);
  std::unordered_set<Path> seen;
  for (int i = 0; i <= frames; ++i) {
    const Frame frame = client.Update(path.At(static_cast<double>(i) / frames));
    ASSERT_TRUE(frame.check.crack_free()) << "frame " << i << ": " << frame.check.problem;
    for (const DrawnTile& tile : frame.tiles) {
      ASSERT_NE(tile.tile, nullptr);
      EXPECT_EQ(tile.tile->facts.path, tile.path);
      seen.insert(tile.path);
    }
    std::this_thread::sleep_for(milliseconds(5));
  }
  Frame last;
  for (int i = 0; i < 2000; ++i) {
    last = client.Update(path.At(1));
    ASSERT_TRUE(last.check.crack_free()) << last.check.problem;
    if (last.missing == 0) break;
    std::this_thread::sleep_for(milliseconds(10));
  }
  EXPECT_EQ(last.missing, 0u);
  EXPECT_EQ(last.in_flight, 0u);
  EXPECT_EQ(last.tiles.size(), last.selected);  // everything selected is drawn
  EXPECT_GT(last.max_level, 6);
  const ClientStats stats = client.stats();
  EXPECT_GT(stats.tiles_received, 50u);
  EXPECT_EQ(stats.latency_ms.size(), stats.tiles_received);
  EXPECT_GT(stats.bytes, 0u);
  EXPECT_EQ(stats.tiles_failed, 0u);
  EXPECT_LE(stats.tiles_received + stats.tiles_cancelled, stats.tiles_requested);
  EXPECT_GT(seen.size(), 4u);
}

TEST(Client, StreamFlightDrawsACompleteRestrictedCoverEveryFrame) {
  auto server = StartServer();
  ASSERT_NE(server, nullptr);
  int tiles_called = 0;
  ClientOptions options = SmallClient(*server, TransportKind::kStream);
  options.on_tile = [&](const TileKey&, const TilePtr& tile) {
    EXPECT_NE(tile, nullptr);
    ++tiles_called;
  };
  auto client = Client::Connect(options);
  ASSERT_TRUE(client.ok()) << client.status().ToString();
  EXPECT_STREQ((*client)->transport_name(), "stream");
  FlyAndCheck(**client, 90);
  EXPECT_EQ(static_cast<uint64_t>(tiles_called), (*client)->stats().tiles_received);
}

TEST(Client, HttpFlightDrawsACompleteRestrictedCoverEveryFrame) {
  auto server = StartServer();
  ASSERT_NE(server, nullptr);
  auto client = Client::Connect(SmallClient(*server, TransportKind::kHttp));
  ASSERT_TRUE(client.ok()) << client.status().ToString();
  EXPECT_STREQ((*client)->transport_name(), "http");
  FlyAndCheck(**client, 90);
}

TEST(Client, FallsBackToHttpWhenTheStreamIsRefused) {
  server::ServerConfig config = TestConfig();
  config.max_streams = 0;  // every upgrade is answered 503
  auto server = StartServer(config);
  ASSERT_NE(server, nullptr);
  auto client = Client::Connect(SmallClient(*server, TransportKind::kAuto));
  ASSERT_TRUE(client.ok()) << client.status().ToString();
  EXPECT_STREQ((*client)->transport_name(), "http");
  FlyAndCheck(**client, 30);
  // Stream only: the refusal is the error.
  auto strict = Client::Connect(SmallClient(*server, TransportKind::kStream));
  ASSERT_FALSE(strict.ok());
  EXPECT_EQ(strict.status().code(), generator::StatusCode::kUnavailable);
}

TEST(Client, TheFacesAreLoadedByConnect) {
  auto server = StartServer();
  ASSERT_NE(server, nullptr);
  auto client = Client::Connect(SmallClient(*server, TransportKind::kAuto));
  ASSERT_TRUE(client.ok()) << client.status().ToString();
  EXPECT_EQ((*client)->stats().tiles_received, 4u);
  proto::Camera far;
  far.position = {0, 0, 50};
  const Frame frame = (*client)->Update(far);
  EXPECT_EQ(frame.tiles.size(), 4u);
  EXPECT_TRUE(frame.check.crack_free());
  EXPECT_EQ(frame.missing, 0u);
}

TEST(Client, AnUnreachableServerIsUnavailable) {
  uint16_t port = 0;
  {
    auto server = StartServer();
    ASSERT_NE(server, nullptr);
    port = server->port();
  }
  ClientOptions options;
  options.server = "http://127.0.0.1:" + std::to_string(port);
  options.connect_timeout = milliseconds(2000);
  auto client = Client::Connect(options);
  ASSERT_FALSE(client.ok());
  EXPECT_EQ(client.status().code(), generator::StatusCode::kUnavailable);
  options.server = "https://example.com";
  EXPECT_EQ(Client::Connect(options).status().code(), generator::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace planet::client
