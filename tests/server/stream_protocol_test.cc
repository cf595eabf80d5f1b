// The stream's client messages (proto/STREAM.md §1), parsed without a socket.
#include "stream_protocol.h"

#include <gtest/gtest.h>

#include <string>

namespace planet::server {
namespace {

const PlanetKey kPlanet{};

TEST(StreamProtocol, AWantListsItsTilesWithDefaults) {
  auto m = ParseClientMessage(
      R"({"type":"want","tiles":[{"id":3,"path":"CLT","depth":6,"format":"fpt","priority":2.5,
          "skirts":true},{"id":4,"path":"root","depth":1,"format":"glb"}],"extra":1})",
      kPlanet, 1024);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  const auto& want = std::get<WantMessage>(*m);
  ASSERT_EQ(want.tiles.size(), 2u);
  EXPECT_EQ(want.tiles[0].id, 3u);
  EXPECT_EQ(want.tiles[0].key.path.ToString(), "CLT");
  EXPECT_EQ(want.tiles[0].key.depth, 6);
  EXPECT_EQ(want.tiles[0].key.format, proto::Format::kFpt);
  EXPECT_TRUE(want.tiles[0].key.skirts);
  EXPECT_EQ(want.tiles[0].priority, 2.5);
  EXPECT_TRUE(want.tiles[1].key.path.is_root());
  EXPECT_FALSE(want.tiles[1].key.skirts);
  EXPECT_EQ(want.tiles[1].priority, 0);
}

TEST(StreamProtocol, ACancelTakesIdsPathsOrAll) {
  auto m = ParseClientMessage(R"({"type":"cancel","ids":[1,2],"paths":["C","root"]})", kPlanet, 8);
  ASSERT_TRUE(m.ok());
  const auto& cancel = std::get<CancelMessage>(*m);
  EXPECT_EQ(cancel.ids, (std::vector<uint32_t>{1, 2}));
  ASSERT_EQ(cancel.paths.size(), 2u);
  EXPECT_TRUE(cancel.paths[1].is_root());
  auto all = ParseClientMessage(R"({"type":"cancel","all":true})", kPlanet, 8);
  ASSERT_TRUE(all.ok());
  EXPECT_TRUE(std::get<CancelMessage>(*all).all);
}

TEST(StreamProtocol, ACameraHasDefaults) {
  auto m = ParseClientMessage(R"({"type":"camera","position":[0,0,3]})", kPlanet, 8);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  const auto& camera = std::get<CameraMessage>(*m);
  EXPECT_EQ(camera.position[2], 3);
  EXPECT_EQ(camera.fov_y_degrees, 60);
  EXPECT_EQ(camera.depth, 5);
  EXPECT_EQ(camera.format, proto::Format::kFpt);
  EXPECT_TRUE(camera.skirts);
}

TEST(StreamProtocol, MalformedMessagesAreErrorsThatDoNotEchoTheInput) {
  const char* bad[] = {
      "",
      "ZZQQ",
      "[1,2]",
      R"({"type":1})",
      R"({"type":"ZZQQ"})",
      R"({"type":"want"})",
      R"({"type":"want","tiles":{}})",
      R"({"type":"want","tiles":[1]})",
      R"({"type":"want","tiles":[{"path":"C","depth":1,"format":"fpt"}]})",
      R"({"type":"want","tiles":[{"id":"1","path":"C","depth":1,"format":"fpt"}]})",
      R"({"type":"want","tiles":[{"id":1.5,"path":"C","depth":1,"format":"fpt"}]})",
      R"({"type":"want","tiles":[{"id":2147483648,"path":"C","depth":1,"format":"fpt"}]})",
      R"({"type":"want","tiles":[{"id":-1,"path":"C","depth":1,"format":"fpt"}]})",
      R"({"type":"want","tiles":[{"id":1,"path":"ZZQQ","depth":1,"format":"fpt"}]})",
      R"({"type":"want","tiles":[{"id":1,"path":"","depth":1,"format":"fpt"}]})",
      R"({"type":"want","tiles":[{"id":1,"path":"CCCCCCCCCCCCCCCCCCCCCCCCCCCCCCC","depth":0,"format":"fpt"}]})",
      R"({"type":"want","tiles":[{"id":1,"path":"C","depth":-1,"format":"fpt"}]})",
      R"({"type":"want","tiles":[{"id":1,"path":"C","depth":1e3,"format":"fpt"}]})",
      R"({"type":"want","tiles":[{"id":1,"path":"C","depth":9,"format":"fpt"}]})",
      R"({"type":"want","tiles":[{"id":1,"path":"root","depth":0,"format":"fpt"}]})",
      R"({"type":"want","tiles":[{"id":1,"path":"root","depth":2,"format":"fpt","skirts":true}]})",
      R"({"type":"want","tiles":[{"id":1,"path":"C","depth":2,"format":"ZZQQ"}]})",
      R"({"type":"want","tiles":[{"id":1,"path":"C","depth":2,"format":"fpt","skirts":1}]})",
      R"({"type":"want","tiles":[{"id":1,"path":"C","depth":2,"format":"fpt","priority":"high"}]})",
      R"({"type":"want","tiles":[{"id":1,"path":"C","depth":2,"format":"fpt"},{"id":2,"path":"C","depth":2,"format":"fpt"},{"id":3,"path":"C","depth":2,"format":"fpt"}]})",
      R"({"type":"cancel"})",
      R"({"type":"cancel","ids":"ZZQQ"})",
      R"({"type":"cancel","paths":["ZZQQ"]})",
      R"({"type":"camera"})",
      R"({"type":"camera","position":[0,0]})",
      R"({"type":"camera","position":[0,0,"ZZQQ"]})",
      R"({"type":"camera","position":[0,0,3],"fov_y_degrees":0})",
      R"({"type":"camera","position":[0,0,3],"depth":0})",
  };
  for (const char* text : bad) {
    SCOPED_TRACE(text);
    auto m = ParseClientMessage(text, kPlanet, /*max_tiles=*/2);
    ASSERT_FALSE(m.ok());
    EXPECT_TRUE(m.status().code() == generator::StatusCode::kInvalidArgument ||
                m.status().code() == generator::StatusCode::kOutOfRange);
    EXPECT_EQ(m.status().message().find("ZZQQ"), std::string::npos) << m.status().message();
  }
}

TEST(StreamProtocol, ErrorFramesAreJson) {
  EXPECT_EQ(StreamErrorText("invalid_argument", "bad"),
            R"({"code":"invalid_argument","message":"bad","type":"error"})");
  EXPECT_EQ(StreamErrorText("too_many_wants", "full", {3, 4}),
            R"({"code":"too_many_wants","ids":[3,4],"message":"full","type":"error"})");
  EXPECT_EQ(StreamTileErrorText(5, Status::Unavailable("busy")),
            R"({"code":"unavailable","id":5,"message":"busy","type":"tile_error"})");
}

}  // namespace
}  // namespace planet::server
