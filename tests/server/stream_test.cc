// The level-of-detail stream (proto/STREAM.md) over a real WebSocket: hello, tiles and their
// headers, priorities, reprioritising, cancel, malformed messages, limits and a client that stops
// reading.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "generation_gate.h"
#include "metrics.h"
#include "planet/proto/formats.h"
#include "planet/proto/lod.h"
#include "stream_client.h"

namespace planet::server::testing {
namespace {

Json WantOne(uint32_t id, const std::string& path, int depth, const char* format,
             double priority = 0) {
  return {{"id", id}, {"path", path}, {"depth", depth}, {"format", format}, {"priority", priority}};
}

std::string ErrorCode(const Response& r) {
  const Json j = Json::parse(r.body(), nullptr, false);
  return j.is_object() && j.contains("error") ? j["error"].value("code", "") : "";
}

Json Want(std::vector<Json> tiles) { return {{"type", "want"}, {"tiles", tiles}}; }

class StreamTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config_.workers = 1;  // generations in the order the stream starts them
    server_ = StartServer(config_);
    ASSERT_NE(server_, nullptr);
  }
  uint16_t port() const { return server_->port(); }
  // Reads the hello first; a failure is a test failure.
  std::unique_ptr<StreamClient> Connect(const std::string& target = "/v1/planets/0/stream") {
    auto client = std::make_unique<StreamClient>(port(), target);
    EXPECT_TRUE(client->connected()) << client->error().message();
    auto hello = client->ReadJson();
    EXPECT_TRUE(hello.has_value());
    if (hello) {
      EXPECT_EQ((*hello)["type"], "hello");
    }
    return client;
  }

  ServerConfig config_ = TestConfig();
  std::unique_ptr<Server> server_;
};

TEST_F(StreamTest, HelloCarriesThePlanetAndTheLimits) {
  StreamClient client(port(), "/v1/planets/9/stream?roughness=0.5");
  ASSERT_TRUE(client.connected()) << client.error().message();
  auto hello = client.ReadJson();
  ASSERT_TRUE(hello.has_value());
  EXPECT_EQ((*hello)["type"], "hello");
  EXPECT_EQ((*hello)["version"], 1);
  EXPECT_EQ((*hello)["planet"]["seed"], 9);
  EXPECT_EQ((*hello)["planet"]["roughness"], 0.5);
  EXPECT_EQ((*hello)["limits"]["max_pending_wants"], 1024);
  EXPECT_EQ((*hello)["limits"]["max_message_bytes"], 65536);
}

TEST_F(StreamTest, WantedTilesArriveWithTheirHeadersAndTheHttpBytes) {
  auto client = Connect();
  ASSERT_FALSE(client->SendJson(
      Want({WantOne(1, "CL", 3, "fpt"),
            WantOne(2, "root", 2, "glb"),
            {{"id", 3}, {"path", "TTR"}, {"depth", 2}, {"format", "drc"}, {"skirts", true}}})));
  std::map<uint32_t, Frame> frames;
  for (int i = 0; i < 3; ++i) {
    auto frame = client->Read();
    ASSERT_TRUE(frame.has_value()) << client->last_error().message();
    ASSERT_TRUE(frame->binary);
    frames[frame->header().id] = *frame;
  }
  ASSERT_EQ(frames.size(), 3u);
  const struct {
    uint32_t id;
    const char* http;
    const char* path;
    int depth;
    bool skirts;
  } expected[] = {{1, "/v1/planets/0/tiles/CL.fpt?depth=3", "CL", 3, false},
                  {2, "/v1/planets/0/tiles/root.glb?depth=2", "", 2, false},
                  {3, "/v1/planets/0/tiles/TTR.drc?depth=2&skirts=1", "TTR", 2, true}};
  for (const auto& e : expected) {
    SCOPED_TRACE(e.http);
    const proto::StreamTileHeader h = frames[e.id].header();
    EXPECT_EQ(h.path.ToString(), e.path);
    EXPECT_EQ(h.depth, e.depth);
    EXPECT_EQ(h.skirts, e.skirts);
    const Response http_tile = Fetch(port(), e.http);
    ASSERT_EQ(http_tile.result_int(), 200u);
    EXPECT_TRUE(frames[e.id].tile_bytes() == http_tile.body());
    EXPECT_TRUE(proto::Decode(frames[e.id].tile_bytes()).ok());
  }
}

TEST_F(StreamTest, HigherPriorityIsSentFirstAndAWantCanBeReprioritised) {
  auto client = Connect();
  {
    GenerationGate gate(*server_);
    // Listed in ascending priority: sent in descending priority.
    std::vector<Json> tiles;
    for (uint32_t i = 1; i <= 6; ++i)
      tiles.push_back(WantOne(i, "CCC" + std::string(i, 'L'), 2, "fpt", i));
    ASSERT_FALSE(client->SendJson(Want(tiles)));
    // Id 1 (lowest) moves to the top of what is still queued (6 and 5 are generating).
    ASSERT_FALSE(client->SendJson(Want({WantOne(1, "CCCL", 2, "fpt", 100)})));
    std::this_thread::sleep_for(milliseconds(200));  // both messages read before the release
  }
  std::vector<uint32_t> order;
  for (int i = 0; i < 6; ++i) {
    auto frame = client->Read();
    ASSERT_TRUE(frame.has_value());
    order.push_back(frame->header().id);
  }
  EXPECT_EQ(order, (std::vector<uint32_t>{6, 5, 1, 4, 3, 2}));
}

TEST_F(StreamTest, CancelledTilesAreNeitherSentNorGenerated) {
  auto client = Connect();
  const uint64_t before = server_->tiles().generations();
  {
    GenerationGate gate(*server_);
    std::vector<Json> tiles;
    for (uint32_t i = 1; i <= 8; ++i)
      tiles.push_back(WantOne(i, "LR" + std::string(i, 'T'), 2, "fpt", 10 - i));
    ASSERT_FALSE(client->SendJson(Want(tiles)));  // 1 and 2 start generating
    ASSERT_FALSE(client->SendJson({{"type", "cancel"}, {"ids", {2, 3, 4}}}));
    ASSERT_FALSE(client->SendJson({{"type", "cancel"}, {"paths", {"LRTTTTT", "LRTTTTTT"}}}));
    std::this_thread::sleep_for(milliseconds(200));
  }
  // Priorities 9 (id 1) down to 2 (id 8); cancelled: 2, 3, 4 by id, 5 and 6 by path. 2 was
  // generating already: it finishes (and is cached) but is not sent; 3 to 6 never generate.
  std::set<uint32_t> received;
  for (int i = 0; i < 3; ++i) {
    auto frame = client->Read();
    ASSERT_TRUE(frame.has_value());
    received.insert(frame->header().id);
  }
  EXPECT_EQ(received, (std::set<uint32_t>{1, 7, 8}));
  // A last want shows nothing else was on its way.
  ASSERT_FALSE(client->SendJson(Want({WantOne(50, "RRRR", 1, "fpt")})));
  auto last = client->Read();
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(last->header().id, 50u);
  EXPECT_EQ(server_->tiles().generations(), before + 5);  // 1, 2, 7, 8 and 50
}

TEST_F(StreamTest, ACameraGetsTheServersRestrictedCutMostNeededFirst) {
  auto client = Connect();
  auto planet = generator::Planet::Create({});
  ASSERT_TRUE(planet.ok());
  proto::Camera camera;
  camera.position = {0.3, 0.2, 1.6};
  proto::LodOptions options;
  options.tile_depth = 3;
  options.max_screen_error_px = 4;
  const auto cut = proto::SelectCut(*planet, camera, options);
  ASSERT_GT(cut.size(), 4u);
  ASSERT_FALSE(client->SendJson({{"type", "camera"},
                                 {"position", {0.3, 0.2, 1.6}},
                                 {"depth", 3},
                                 {"max_screen_error", 4},
                                 {"format", "fpt"}}));
  std::vector<generator::Path> received;
  for (size_t i = 0; i < cut.size(); ++i) {
    auto frame = client->Read();
    ASSERT_TRUE(frame.has_value()) << i;
    const proto::StreamTileHeader h = frame->header();
    EXPECT_GE(h.id, proto::kServerChosenIdBase);
    EXPECT_EQ(h.depth, 3);
    EXPECT_TRUE(h.skirts);
    received.push_back(h.path);
  }
  EXPECT_TRUE(proto::CheckCut(received).crack_free()) << proto::CheckCut(received).problem;
  // The first tile sent is one the camera needs most (largest screen-space error).
  double top = 0;
  for (const auto& node : cut) top = std::max(top, node.visible ? node.sse : 0);
  for (const auto& node : cut) {
    if (node.path == received.front()) {
      EXPECT_GE(node.sse, top * 0.999);
    }
  }
  // The same camera again: nothing new to send; a closer one: only the tiles it adds.
  ASSERT_FALSE(client->SendJson({{"type", "camera"},
                                 {"position", {0.3, 0.2, 1.6}},
                                 {"depth", 3},
                                 {"max_screen_error", 4},
                                 {"format", "fpt"}}));
  camera.position = {0.3, 0.2, 1.2};
  const auto closer = proto::SelectCut(*planet, camera, options);
  std::set<uint64_t> had;
  for (const auto& p : received) had.insert(p.id());
  size_t added = 0;
  for (const auto& node : closer) added += had.count(node.path.id()) == 0;
  ASSERT_GT(added, 0u);
  ASSERT_FALSE(client->SendJson({{"type", "camera"},
                                 {"position", {0.3, 0.2, 1.2}},
                                 {"depth", 3},
                                 {"max_screen_error", 4},
                                 {"format", "fpt"}}));
  for (size_t i = 0; i < added; ++i) {
    auto frame = client->Read();
    ASSERT_TRUE(frame.has_value()) << i;
    EXPECT_EQ(had.count(frame->header().path.id()), 0u);
  }
}

TEST_F(StreamTest, MalformedMessagesAreAnsweredWithErrorsThenTheStreamIsClosed) {
  auto client = Connect();
  const std::vector<std::pair<std::string, const char*>> bad = {
      {"not json", "invalid_argument"},
      {R"({"type":"dance"})", "invalid_argument"},
      {R"({"tiles":[]})", "invalid_argument"},
      {R"({"type":"want","tiles":[{"id":1,"path":"ZZQQ","depth":2,"format":"fpt"}]})",
       "invalid_argument"},
      {R"({"type":"want","tiles":[{"id":1,"path":"C","depth":9,"format":"fpt"}]})", "out_of_range"},
      {R"({"type":"want","tiles":[{"id":0,"path":"C","depth":2,"format":"fpt"}]})", "out_of_range"},
      {R"({"type":"want","tiles":[{"id":1,"path":"C","depth":2,"format":"png"}]})",
       "invalid_argument"},
  };
  for (const auto& [text, code] : bad) {
    SCOPED_TRACE(text);
    ASSERT_FALSE(client->SendText(text));
    auto error = client->ReadJson();
    ASSERT_TRUE(error.has_value());
    EXPECT_EQ((*error)["type"], "error");
    EXPECT_EQ((*error)["code"], code);
    // Never the client's text in the answer.
    EXPECT_EQ(error->dump().find("ZZQQ"), std::string::npos);
    EXPECT_EQ(error->dump().find("dance"), std::string::npos);
  }
  // A good message still works between bad ones.
  ASSERT_FALSE(client->SendJson(Want({WantOne(7, "C", 1, "fpt")})));
  auto tile = client->Read();
  ASSERT_TRUE(tile.has_value());
  EXPECT_TRUE(tile->binary);
  // The eighth error closes the stream with 1008 (a binary frame is one too).
  ASSERT_FALSE(client->SendBinary("\x01\x02"));
  while (client->Read(milliseconds(10000))) {
  }
  EXPECT_EQ(client->last_error(), websocket::error::closed);
  EXPECT_EQ(client->close_reason().code, websocket::close_code::policy_error);
}

TEST_F(StreamTest, TooManyPendingWantsAreRefusedWhole) {
  auto client = Connect();
  GenerationGate gate(*server_);
  std::vector<Json> tiles;
  for (uint32_t i = 1; i <= 1000; ++i) tiles.push_back(WantOne(i, "C", 1, "fpt"));
  ASSERT_FALSE(client->SendJson(Want(tiles)));
  tiles.clear();
  for (uint32_t i = 1001; i <= 1100; ++i) tiles.push_back(WantOne(i, "C", 1, "fpt"));
  ASSERT_FALSE(client->SendJson(Want(tiles)));
  auto error = client->ReadJson();
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ((*error)["code"], "too_many_wants");
  // It names the refused wants, and is no malformed message: refused again and again, the stream
  // stays open.
  ASSERT_EQ((*error)["ids"].size(), 100u);
  EXPECT_EQ((*error)["ids"][0], 1001);
  for (int i = 0; i < 10; ++i) {
    ASSERT_FALSE(client->SendJson(Want(tiles)));
    auto again = client->ReadJson();
    ASSERT_TRUE(again.has_value());
    EXPECT_EQ((*again)["code"], "too_many_wants");
  }
}

TEST_F(StreamTest, AnOversizedMessageClosesTheStream) {
  auto client = Connect();
  ASSERT_FALSE(client->SendText(std::string(70000, ' ')));
  while (client->Read(milliseconds(10000))) {
  }
  // Closed with 1009, or reset while the rest of the message was still arriving.
  EXPECT_NE(client->last_error(), beast::error::timeout);
  if (client->last_error() == websocket::error::closed) {
    EXPECT_EQ(client->close_reason().code, websocket::close_code::too_big);
  }
}

TEST_F(StreamTest, WithoutAnUpgradeTheStreamIsA400) {
  const Response r = Fetch(port(), "/v1/planets/0/stream");
  EXPECT_EQ(r.result_int(), 400u);
  EXPECT_EQ(ErrorCode(r), "invalid_argument");
  StreamClient bad(port(), "/v1/planets/0/stream?roughness=7");
  EXPECT_FALSE(bad.connected());
}

TEST(StreamLimits, AClientThatStopsReadingStaysWithinItsBoundAndIsDropped) {
  ServerConfig config = TestConfig();
  config.stream_max_queued_bytes = size_t{1} << 20;
  config.stream_write_timeout = milliseconds(1500);
  auto server = StartServer(config);
  ASSERT_NE(server, nullptr);
  {
    StreamClient client(server->port(), "/v1/planets/0/stream", /*receive_buffer=*/4096);
    ASSERT_TRUE(client.connected());
    // ~40 depth-8 glb tiles, ~320 KB each: far more than the bound and the socket buffers.
    std::vector<Json> tiles;
    const char* letters = "LTCR";
    for (uint32_t i = 0; i < 40; ++i) {
      std::string path = "C";
      for (uint32_t k = i; path.size() < 4; k /= 4) path += letters[k % 4];
      tiles.push_back(WantOne(i + 1, path, 8, "glb"));
    }
    ASSERT_FALSE(client.SendJson(Want(tiles)));
    // The client never reads again. The server holds at most the bound plus one tile and
    // the tiles generating, then drops the stream.
    int64_t peak = 0;
    bool dropped = false;
    for (int i = 0; i < 1000 && !dropped; ++i) {
      peak = std::max(peak, server->metrics().stream_queued_bytes());
      dropped = server->metrics().open_streams() == 0;
      std::this_thread::sleep_for(milliseconds(20));
    }
    EXPECT_TRUE(dropped);
    EXPECT_GT(peak, 0);
    // STREAM.md §3: the bound, plus the tile that crossed it and the two generating.
    EXPECT_LE(peak, static_cast<int64_t>(config.stream_max_queued_bytes + 3 * 330000));
  }
  EXPECT_EQ(Fetch(server->port(), "/healthz").result_int(), 200u);
  EXPECT_EQ(server->metrics().stream_queued_bytes(), 0);
}

TEST(StreamLimits, StreamsBeyondTheLimitAre503) {
  ServerConfig config = TestConfig();
  config.max_streams = 1;
  auto server = StartServer(config);
  ASSERT_NE(server, nullptr);
  StreamClient first(server->port());
  ASSERT_TRUE(first.connected());
  ASSERT_TRUE(first.ReadJson().has_value());
  StreamClient second(server->port());
  EXPECT_FALSE(second.connected());
  EXPECT_EQ(second.handshake_response().result_int(), 503u);
}

}  // namespace
}  // namespace planet::server::testing
