// The reply header table (reply_headers.h): both ways a reply is written — set on a Beast message,
// or pre-rendered as text for a cached tile — write the same headers for the same reply.
#include "reply_headers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "gzip.h"
#include "http_session.h"
#include "test_client.h"

namespace planet::server::testing {
namespace {

// The header lines Beast writes for `headers` (without the status line and the blank line).
std::string BeastHeaderLines(const HeaderList& headers) {
  http::response<http::empty_body> message{http::status::ok, 11};
  SetHeaders(headers, message);
  std::ostringstream out;
  out << message.base();
  std::string text = out.str();
  text.erase(0, text.find("\r\n") + 2);  // the status line
  text.resize(text.size() - 2);          // the blank line
  return text;
}

std::string ValueOf(const HeaderList& headers, std::string_view name) {
  for (const auto& [n, v] : headers) {
    if (n == name) return v;
  }
  return "(none)";
}

// A Vary header's tokens, sorted: their order carries no meaning.
std::vector<std::string> VaryTokens(std::string vary) {
  std::vector<std::string> tokens;
  std::istringstream in(vary);
  for (std::string token; std::getline(in, token, ',');) {
    token.erase(0, token.find_first_not_of(' '));
    tokens.push_back(token);
  }
  std::sort(tokens.begin(), tokens.end());
  return tokens;
}

TileKey SomeTile(proto::Format format) {
  TileKey key;
  key.planet.params.seed = 5;
  key.path = *Path::FromString("CLT");
  key.depth = 4;
  key.format = format;
  key.skirts = true;
  return key;
}

TEST(ReplyHeaders, BeastWritesTheTableAsThePrerenderedTextSaysIt) {
  for (const char* origin : {"*", "", "https://viewer.example"}) {
    ServerConfig config;
    config.cors_origin = origin;
    for (bool vary_encoding : {false, true}) {
      SCOPED_TRACE(std::string(origin) + (vary_encoding ? " vary encoding" : ""));
      const HeaderList common = CommonHeaders(config, vary_encoding);
      EXPECT_EQ(BeastHeaderLines(common), RenderHeaderLines(common));
    }
  }
  proto::TileFacts facts;
  facts.center = {0.25, -1.5, 3e-9};
  facts.radius = 0.125;
  facts.min_height = -0.01;
  facts.max_height = 0.02;
  facts.geometric_error = 1e-3;
  facts.position_step = 1.0 / 3;
  for (proto::Format format : {proto::Format::kGlb, proto::Format::kDrc, proto::Format::kFpt}) {
    for (bool gzip : {false, true}) {
      const HeaderList tile = TileHeaders(SomeTile(format), facts, 12345, gzip);
      EXPECT_EQ(BeastHeaderLines(tile), RenderHeaderLines(tile));
    }
  }
}

TEST(ReplyHeaders, CommonHeadersFollowTheCorsOrigin) {
  ServerConfig config;
  config.cors_origin = "*";
  EXPECT_EQ(ValueOf(CommonHeaders(config, false), "Server"), "planet-server");
  EXPECT_EQ(ValueOf(CommonHeaders(config, false), "Access-Control-Allow-Origin"), "*");
  // No credentials with a wildcard origin, so the wildcard exposes every header.
  EXPECT_EQ(ValueOf(CommonHeaders(config, false), "Access-Control-Expose-Headers"), "*");
  EXPECT_EQ(ValueOf(CommonHeaders(config, false), "Vary"), "(none)");  // nothing negotiated
  EXPECT_EQ(ValueOf(CommonHeaders(config, true), "Vary"), "Accept-Encoding");
  config.cors_origin = "https://viewer.example";
  EXPECT_EQ(ValueOf(CommonHeaders(config, false), "Access-Control-Allow-Origin"),
            "https://viewer.example");
  // With credentials possible, `*` would be a header's name: every readable header is listed.
  const std::string listed = ValueOf(CommonHeaders(config, false), "Access-Control-Expose-Headers");
  for (const char* name : {"ETag", "X-Planet-Path", "X-Planet-Depth", "X-Planet-Bounding-Sphere",
                           "X-Planet-Height-Range", "X-Planet-Geometric-Error",
                           "X-Planet-Position-Step", "X-Planet-Format-Version"}) {
    EXPECT_NE(listed.find(name), std::string::npos) << name;
  }
  EXPECT_EQ(ValueOf(CommonHeaders(config, false), "Vary"), "Origin");
  EXPECT_EQ(VaryTokens(ValueOf(CommonHeaders(config, true), "Vary")),
            (std::vector<std::string>{"Accept-Encoding", "Origin"}));
  config.cors_origin = "";
  EXPECT_EQ(ValueOf(CommonHeaders(config, false), "Access-Control-Allow-Origin"), "(none)");
  EXPECT_EQ(ValueOf(CommonHeaders(config, false), "Access-Control-Expose-Headers"), "(none)");
  EXPECT_EQ(ValueOf(CommonHeaders(config, true), "Vary"), "Accept-Encoding");
}

TEST(ReplyHeaders, TileHeadersNameTheRepresentation) {
  const TileKey key = SomeTile(proto::Format::kFpt);
  const HeaderList identity = TileHeaders(key, {}, 77, false);
  const HeaderList gzip = TileHeaders(key, {}, 66, true);
  EXPECT_EQ(ValueOf(identity, "ETag"), TileEtag(key));
  EXPECT_EQ(ValueOf(gzip, "ETag"), TileGzipEtag(key));
  EXPECT_EQ(ValueOf(identity, "Content-Length"), "77");
  EXPECT_EQ(ValueOf(gzip, "Content-Length"), "66");
  EXPECT_EQ(ValueOf(identity, "Content-Encoding"), "(none)");
  EXPECT_EQ(ValueOf(gzip, "Content-Encoding"), "gzip");
  EXPECT_EQ(ValueOf(identity, "Cache-Control"), kImmutable);
  EXPECT_EQ(ValueOf(identity, "X-Planet-Path"), "CLT");
  EXPECT_EQ(ValueOf(TileHeaders(TileKey{}, {}, 1, false), "X-Planet-Path"), "root");
}

// A cached tile's 200 is pre-rendered; its 304 and every other reply go through Beast. The
// headers they share must not drift apart.
TEST(ReplyHeaders, APrerenderedTileAndItsBeastRepliesCarryTheSameHeaders) {
  for (const char* origin : {"*", "", "https://viewer.example"}) {
    SCOPED_TRACE(origin);
    ServerConfig config = TestConfig();
    config.cors_origin = origin;
    auto server = StartServer(config);
    ASSERT_NE(server, nullptr);
    const std::string target = "/v1/planets/3/tiles/CT.fpt?depth=2";
    const Response tile = Fetch(server->port(), target);
    ASSERT_EQ(tile.result_int(), 200u);
    const Response again = Fetch(server->port(), target);  // a cache hit
    const Response unchanged =
        Fetch(server->port(), target, {{"If-None-Match", HeaderOf(tile, "ETag")}});
    ASSERT_EQ(unchanged.result_int(), 304u);
    const Response planet = Fetch(server->port(), "/v1/planets/3");  // Beast, gzip-negotiated
    ASSERT_EQ(planet.result_int(), 200u);
    for (const Response* beast : {&unchanged, &planet}) {
      for (const char* name :
           {"Server", "Access-Control-Allow-Origin", "Access-Control-Expose-Headers"}) {
        EXPECT_EQ(HeaderOf(*beast, name), HeaderOf(tile, name)) << name;
        EXPECT_EQ(HeaderOf(again, name), HeaderOf(tile, name)) << name;
      }
      EXPECT_EQ(VaryTokens(HeaderOf(*beast, "Vary")), VaryTokens(HeaderOf(tile, "Vary")));
    }
    for (const char* name : {"ETag", "Cache-Control"}) {
      EXPECT_EQ(HeaderOf(unchanged, name), HeaderOf(tile, name)) << name;
    }
    EXPECT_EQ(HeaderOf(tile, "Server"), "planet-server");
  }
}

// ReplyHead against what the hit path sends: for a body large enough to go whole by reference,
// the very head a keep-alive GET receives before it; for a copied one, nothing. The real head is
// split into status line, common headers and the tile's own lines, and ReplyHead is asked about a
// tile of those lines and that body.
TEST(ReplyHeaders, ReplyHeadIsTheHeadAKeepAliveGetReceives) {
  int kept = 0, not_kept = 0;
  for (const char* origin : {"*", "", "https://viewer.example"}) {
    ServerConfig config = TestConfig();
    config.cors_origin = origin;
    auto server = StartServer(config);
    ASSERT_NE(server, nullptr);
    for (const char* target :
         {"/v1/planets/21/tiles/CL.glb?depth=7", "/v1/planets/21/tiles/CL.fpt?depth=8",
          "/v1/planets/21/tiles/CL.fpt?depth=4"}) {
      SCOPED_TRACE(std::string(origin) + " " + target);
      ASSERT_EQ(Fetch(server->port(), target).result_int(), 200u);  // cached: the hit path next
      Client client(server->port());
      ASSERT_FALSE(client.SendRaw(RequestText("GET", target, {})));
      client.ShutdownSend();
      std::string reply;
      ASSERT_TRUE(client.WaitClosed(kIoTimeout, &reply));
      const size_t head = reply.find("\r\n\r\n") + 4;
      ASSERT_NE(head, std::string::npos + 4);
      const proto::Format format = std::string_view(target).find(".glb") != std::string_view::npos
                                       ? proto::Format::kGlb
                                       : proto::Format::kFpt;
      const std::string common =
          RenderHeaderLines(CommonHeaders(config, HasGzipRepresentation(format)));
      ASSERT_EQ(reply.substr(0, kOkStatusLine.size()), kOkStatusLine);
      ASSERT_EQ(reply.substr(kOkStatusLine.size(), common.size()), common);
      CachedTile tile;
      tile.bytes = std::string_view(reply).substr(head);
      tile.header_lines = reply.substr(kOkStatusLine.size() + common.size(),
                                       head - 2 - kOkStatusLine.size() - common.size());
      EXPECT_EQ(KeepAliveHead(common, tile.header_lines), reply.substr(0, head));
      TileKey key = SomeTile(format);
      const std::string kept_head = ReplyHead(config, kWholeReplyMinBytes)(key, tile);
      if (tile.bytes.size() >= kWholeReplyMinBytes) {
        EXPECT_EQ(kept_head, reply.substr(0, head));
        ++kept;
      } else {
        EXPECT_EQ(kept_head, "");
        ++not_kept;
      }
    }
  }
  EXPECT_EQ(kept, 6);  // glb 7 and fpt 8 for each origin
  EXPECT_EQ(not_kept, 3);
}

}  // namespace
}  // namespace planet::server::testing
