// Both transports against a real planet-server: tiles arrive decoded, in priority order with a
// single generation worker, and cancelled wants never arrive.
#include <gtest/gtest.h>

#include <set>

#include "planet/client/planet_metadata.h"
#include "server_fixture.h"

namespace planet::client {
namespace {

using namespace testing;  // NOLINT

server::ServerConfig OneWorker() {
  server::ServerConfig config = TestConfig();
  config.workers = 1;  // generations in the order they are started
  return config;
}

StatusOr<std::unique_ptr<Transport>> Stream(const server::Server& server, Arrivals& arrivals) {
  StreamOptions options;
  options.target = "/v1/planets/0/stream";
  return ConnectStream(AddressOf(server), options, arrivals.Callback());
}

StatusOr<std::unique_ptr<Transport>> Http(const server::Server& server, Arrivals& arrivals,
                                          int connections = 2) {
  auto meta = FetchPlanet(AddressOf(server), "/v1/planets/0", milliseconds(10000));
  if (!meta.ok()) return meta.status();
  HttpOptions options;
  options.tile_template = meta->tile_template;
  options.tile_with_skirts_template = meta->tile_with_skirts_template;
  options.connections = connections;
  return StartHttp(AddressOf(server), options, arrivals.Callback());
}

const char* const kPaths[] = {"CLL", "CLC", "CLR", "CTL", "CTT"};

// With generations held, X (already generating) first, then the rest highest priority first.
void ExpectPriorityOrder(server::Server& server, Transport& transport, Arrivals& arrivals) {
  GenerationGate gate(server);
  transport.Want({{1, Key("CLT"), 100}});
  ASSERT_TRUE(gate.WaitEntered(1));
  std::vector<WantedTile> wants;
  for (uint32_t i = 0; i < 5; ++i) wants.push_back({2 + i, Key(kPaths[i]), 1.0 + i});
  transport.Want(wants);
  std::this_thread::sleep_for(milliseconds(200));  // the server has read them
  gate.Open();
  ASSERT_TRUE(arrivals.WaitFor(6));
  std::vector<uint32_t> order;
  for (const TileArrival& arrival : arrivals.Get()) {
    EXPECT_TRUE(arrival.status.ok()) << arrival.status.ToString();
    order.push_back(arrival.id);
  }
  EXPECT_EQ(order, (std::vector<uint32_t>{1, 6, 5, 4, 3, 2}));
}

TEST(StreamTransport, DeliversDecodedTilesOfTheWantedKey) {
  auto server = StartServer();
  ASSERT_NE(server, nullptr);
  Arrivals arrivals;
  auto transport = Stream(*server, arrivals);
  ASSERT_TRUE(transport.ok()) << transport.status().ToString();
  EXPECT_STREQ((*transport)->name(), "stream");
  (*transport)->Want({{7, Key("CTR", 4), 1}, {8, Key("L", 2), 2}});
  ASSERT_TRUE(arrivals.WaitFor(2));
  for (const TileArrival& arrival : arrivals.Get()) {
    ASSERT_TRUE(arrival.status.ok()) << arrival.status.ToString();
    EXPECT_EQ(arrival.tile->facts.path, arrival.key.path);
    EXPECT_EQ(arrival.tile->facts.depth, arrival.key.depth);
    EXPECT_TRUE(arrival.tile->facts.skirts);
    EXPECT_GT(arrival.wire_bytes, 0u);
  }
  // Both generate at once on the server's two workers, so either may come first (the order of
  // priorities is TilesArriveInPriorityOrder's, with one worker).
  std::set<uint32_t> ids;
  for (const TileArrival& arrival : arrivals.Get()) ids.insert(arrival.id);
  EXPECT_EQ(ids, (std::set<uint32_t>{7, 8}));
}

TEST(StreamTransport, TilesArriveInPriorityOrder) {
  auto server = StartServer(OneWorker());
  ASSERT_NE(server, nullptr);
  Arrivals arrivals;
  auto transport = Stream(*server, arrivals);
  ASSERT_TRUE(transport.ok()) << transport.status().ToString();
  ExpectPriorityOrder(*server, **transport, arrivals);
}

TEST(StreamTransport, CancelledTilesDoNotArrive) {
  auto server = StartServer(OneWorker());
  ASSERT_NE(server, nullptr);
  Arrivals arrivals;
  auto transport = Stream(*server, arrivals);
  ASSERT_TRUE(transport.ok()) << transport.status().ToString();
  GenerationGate gate(*server);
  (*transport)->Want({{1, Key("CLT"), 100}});
  ASSERT_TRUE(gate.WaitEntered(1));
  (*transport)->Want({{2, Key("CLL"), 5}, {3, Key("CLC"), 4}, {4, Key("CLR"), 3}});
  std::this_thread::sleep_for(milliseconds(100));
  (*transport)->Cancel({3, 4});
  std::this_thread::sleep_for(milliseconds(200));
  gate.Open();
  ASSERT_TRUE(arrivals.WaitFor(2));
  std::this_thread::sleep_for(milliseconds(500));  // time for anything else to come
  std::vector<uint32_t> ids;
  for (const TileArrival& arrival : arrivals.Get()) ids.push_back(arrival.id);
  EXPECT_EQ(ids, (std::vector<uint32_t>{1, 2}));
  // The server sent nothing for them (not even late), and never generated them.
  EXPECT_EQ((*transport)->stats().late_tiles, 0u);
  EXPECT_EQ(server->tiles().generations(), 2u);
}

TEST(StreamTransport, RefusesImpossibleTilesAndKeepsStreaming) {
  auto server = StartServer();
  ASSERT_NE(server, nullptr);
  Arrivals arrivals;
  auto transport = Stream(*server, arrivals);
  ASSERT_TRUE(transport.ok()) << transport.status().ToString();
  TileKey too_deep = Key("CCCCCCCCCCCCCCCCCCCCCCCCCCCC", 5);  // level 28 + 5 > 30
  (*transport)->Want({{1, too_deep, 1}});
  ASSERT_TRUE(arrivals.WaitFor(1));
  EXPECT_EQ(arrivals.Get()[0].status.code(), generator::StatusCode::kOutOfRange);
  (*transport)->Want({{2, Key("T"), 1}});
  ASSERT_TRUE(arrivals.WaitFor(2));
  EXPECT_TRUE(arrivals.Get()[1].status.ok()) << arrivals.Get()[1].status.ToString();
  EXPECT_FALSE((*transport)->stats().closed);
  EXPECT_EQ((*transport)->stats().server_errors, 0u);
}

TEST(StreamTransport, UpgradeDeclinedIsUnavailable) {
  server::ServerConfig config = TestConfig();
  config.max_streams = 0;
  auto server = StartServer(config);
  ASSERT_NE(server, nullptr);
  Arrivals arrivals;
  auto transport = Stream(*server, arrivals);
  ASSERT_FALSE(transport.ok());
  EXPECT_EQ(transport.status().code(), generator::StatusCode::kUnavailable);
}

TEST(HttpTransport, DeliversDecodedTilesOfTheWantedKey) {
  auto server = StartServer();
  ASSERT_NE(server, nullptr);
  Arrivals arrivals;
  auto transport = Http(*server, arrivals);
  ASSERT_TRUE(transport.ok()) << transport.status().ToString();
  (*transport)->Want({{7, Key("CTR", 4), 1}, {8, Key("L", 2), 2}, {9, Key("R", 3), 0}});
  ASSERT_TRUE(arrivals.WaitFor(3));
  for (const TileArrival& arrival : arrivals.Get()) {
    ASSERT_TRUE(arrival.status.ok()) << arrival.status.ToString();
    EXPECT_EQ(arrival.tile->facts.path, arrival.key.path);
    EXPECT_EQ(arrival.tile->facts.depth, arrival.key.depth);
  }
  EXPECT_EQ((*transport)->stats().wants_sent, 3u);
}

TEST(HttpTransport, TilesArriveInPriorityOrder) {
  auto server = StartServer(OneWorker());
  ASSERT_NE(server, nullptr);
  Arrivals arrivals;
  auto transport = Http(*server, arrivals, /*connections=*/1);
  ASSERT_TRUE(transport.ok()) << transport.status().ToString();
  ExpectPriorityOrder(*server, **transport, arrivals);
}

TEST(HttpTransport, CancelledTilesDoNotArrive) {
  auto server = StartServer(OneWorker());
  ASSERT_NE(server, nullptr);
  Arrivals arrivals;
  auto transport = Http(*server, arrivals, /*connections=*/1);
  ASSERT_TRUE(transport.ok()) << transport.status().ToString();
  GenerationGate gate(*server);
  (*transport)->Want({{1, Key("CLT"), 100}});
  ASSERT_TRUE(gate.WaitEntered(1));
  (*transport)->Want({{2, Key("CLL"), 5}, {3, Key("CLC"), 4}});
  (*transport)->Cancel({1, 3});  // 1 is in flight: it completes, but is not reported
  gate.Open();
  ASSERT_TRUE(arrivals.WaitFor(1));
  std::this_thread::sleep_for(milliseconds(500));
  std::vector<uint32_t> ids;
  for (const TileArrival& arrival : arrivals.Get()) ids.push_back(arrival.id);
  EXPECT_EQ(ids, (std::vector<uint32_t>{2}));
  EXPECT_EQ((*transport)->stats().late_tiles, 1u);
}

TEST(HttpTransport, AnUnreachableServerFailsTheTile) {
  Arrivals arrivals;
  HttpOptions options;
  options.tile_template = "/v1/planets/0/tiles/{path}.{format}?depth={depth}";
  options.tile_with_skirts_template = options.tile_template + "&skirts=1";
  options.connect_timeout = milliseconds(2000);
  // A port nothing listens on: take a free one and close it again.
  uint16_t port = 0;
  {
    auto server = StartServer();
    ASSERT_NE(server, nullptr);
    port = server->port();
  }
  auto transport =
      StartHttp(ServerAddress{"127.0.0.1", std::to_string(port)}, options, arrivals.Callback());
  ASSERT_TRUE(transport.ok());
  (*transport)->Want({{1, Key("L"), 1}});
  ASSERT_TRUE(arrivals.WaitFor(1));
  EXPECT_EQ(arrivals.Get()[0].status.code(), generator::StatusCode::kUnavailable);
}

}  // namespace
}  // namespace planet::client
