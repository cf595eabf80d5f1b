// The 3D Tiles routes over a real socket: tileset.json and the external tileset files, their
// relative links resolved the way a client resolves them, canonical redirects, errors, caching.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "planet/proto/tileset.h"
#include "request.h"
#include "test_client.h"

namespace planet::server::testing {
namespace {

using Json = nlohmann::json;

class TilesetRouteTest : public SharedServerTest<TilesetRouteTest> {};

// A relative reference resolved against an absolute path (RFC 3986 §5.2, the cases used here:
// "a/b?q" and "../a/b?q").
std::string Resolve(std::string base, std::string reference) {
  base = base.substr(0, base.find('?'));
  base = base.substr(0, base.rfind('/') + 1);
  while (reference.substr(0, 3) == "../") {
    reference = reference.substr(3);
    base = base.substr(0, base.rfind('/', base.size() - 2) + 1);
  }
  return base + reference;
}

TEST_F(TilesetRouteTest, ResolveFollowsRfc3986ForTheLinksUsed) {
  EXPECT_EQ(Resolve("/v1/planets/0/tileset.json?radius=1.0", "tiles/C.glb?depth=6"),
            "/v1/planets/0/tiles/C.glb?depth=6");
  EXPECT_EQ(Resolve("/v1/planets/0/tilesets/CCCC.json", "../tiles/C.glb"),
            "/v1/planets/0/tiles/C.glb");
}

TEST_F(TilesetRouteTest, EntryTilesetIsTheBuildersJsonWithCacheHeaders) {
  const Response r = Fetch(port(), "/v1/planets/0/tileset.json");
  ASSERT_EQ(r.result_int(), 200u) << r.body();
  EXPECT_EQ(HeaderOf(r, "Content-Type"), "application/json");
  EXPECT_EQ(HeaderOf(r, "Cache-Control"), "public, max-age=31536000, immutable");
  EXPECT_EQ(HeaderOf(r, "Access-Control-Allow-Origin"), "*");
  EXPECT_EQ(HeaderOf(r, "ETag").size(), 18u);
  const Json j = Json::parse(r.body());
  EXPECT_EQ(j["asset"]["version"], "1.1");
  EXPECT_EQ(j["root"]["transform"][0].get<double>(), proto::kEarthMeanRadiusMetres);
  EXPECT_EQ(j["root"]["refine"], "REPLACE");
  EXPECT_EQ(j["root"]["content"]["uri"], "tiles/root.glb?depth=6");
  EXPECT_EQ(j["root"]["children"][2]["content"]["uri"], "tiles/C.glb?depth=6&skirts=1");
  // Exactly the shared builder's bytes.
  proto::TilesetOptions options;
  const proto::TilesetLinks links{"tiles/{path}.glb?depth=6&skirts=1", "tiles/root.glb?depth=6",
                                  "tilesets/{path}.json"};
  EXPECT_EQ(r.body(),
            *proto::BuildTilesetJson(*generator::Planet::Create({}), Path(), true, options, links));
  EXPECT_LT(r.body().size(), size_t{300} << 10);
}

TEST_F(TilesetRouteTest, RelativeLinksResolveToCanonicalResourcesAllTheWayDown) {
  std::string target = "/v1/planets/5/tileset.json?radius=1000.0&roughness=0.5&water=0.25";
  Response r = Fetch(port(), target);
  ASSERT_EQ(r.result_int(), 200u) << r.body();
  Json j = Json::parse(r.body());
  EXPECT_EQ(j["root"]["transform"][5].get<double>(), 1000.0);
  // Follow the first link to a file at every file level down to the deepest, and the content
  // of each file's root: every link is a canonical target (200, no redirect).
  int files = 1;
  while (true) {
    Json tile = j["root"];
    const std::string content = Resolve(target, tile["content"]["uri"]);
    const Response glb = Fetch(port(), content, {}, "HEAD");
    EXPECT_EQ(glb.result_int(), 200u) << content;
    EXPECT_EQ(HeaderOf(glb, "Content-Type"), "model/gltf-binary") << content;
    EXPECT_NE(content.find("roughness=0.5&"), std::string::npos) << content;
    while (tile.contains("children")) tile = tile["children"][3];
    const std::string uri = tile["content"]["uri"];
    if (uri.find(".json") == std::string::npos) break;
    target = Resolve(target, uri);
    r = Fetch(port(), target);
    ASSERT_EQ(r.result_int(), 200u) << target << r.body();
    EXPECT_LT(r.body().size(), size_t{300} << 10);
    j = Json::parse(r.body());
    EXPECT_FALSE(j["root"].contains("transform"));
    ++files;
  }
  EXPECT_EQ(target,
            "/v1/planets/5/tilesets/RRRRRRRRRRRRRRRRRRRRRRRR.json?roughness=0.5&water=0.25");
  EXPECT_EQ(files, 7);  // node levels 0, 4, ..., 24
}

TEST_F(TilesetRouteTest, FineScaleScheduleIsCarriedIntoEveryLinkAsInTileUrls) {
  const std::string query = "?detail_level=20&detail_roughness=0.5";
  const Response planet = Fetch(port(), "/v1/planets/3" + query);
  ASSERT_EQ(planet.result_int(), 200u) << planet.body();
  const std::string tile_template = Json::parse(planet.body())["urls"]["tile_with_skirts"];
  std::string target = "/v1/planets/3/tileset.json" + query;
  const Json entry = Json::parse(Fetch(port(), target).body());
  const Json& c = entry["root"]["children"][2];
  // The planet's own tile URL template, filled in, relative to the tileset.
  std::string expected = tile_template;
  expected.replace(expected.find("{path}"), 6, "C");
  expected.replace(expected.find("{format}"), 8, "glb");
  expected.replace(expected.find("{depth}"), 7, "6");
  EXPECT_EQ(Resolve(target, c["content"]["uri"]), expected);
  const Response glb = Fetch(port(), expected);
  ASSERT_EQ(glb.result_int(), 200u) << expected;
  // Down to an external file, whose links carry the schedule too.
  Json tile = entry["root"];
  while (tile.contains("children")) tile = tile["children"][0];
  target = Resolve(target, tile["content"]["uri"]);
  EXPECT_EQ(target, "/v1/planets/3/tilesets/LLLL.json" + query);
  const Response file = Fetch(port(), target);
  ASSERT_EQ(file.result_int(), 200u) << file.body();
  EXPECT_EQ(Json::parse(file.body())["root"]["content"]["uri"],
            "../tiles/LLLL.glb?depth=6&detail_level=20&detail_roughness=0.5&skirts=1");
  // Another schedule, another tileset (and ETag).
  EXPECT_NE(HeaderOf(file, "ETag"),
            HeaderOf(Fetch(port(), "/v1/planets/3/tilesets/LLLL.json?detail_level=21"), "ETag"));
}

TEST_F(TilesetRouteTest, TilesetVersionIsTakenLastAsCesiumAppendsItToEveryUri) {
  const std::string v = "v=" + proto::TilesetVersion();
  const Json entry = Json::parse(Fetch(port(), "/v1/planets/0/tileset.json").body());
  EXPECT_EQ(entry["asset"]["tilesetVersion"], proto::TilesetVersion());
  // The same resource, bytes and ETag with `v` last: a tile, an external file, the entry file.
  for (const std::string target :
       {"/v1/planets/0/tiles/C.glb?depth=6&skirts=1", "/v1/planets/0/tiles/root.glb?depth=6",
        "/v1/planets/0/tiles/C.glb?depth=6&skirts=1&water=0.5", "/v1/planets/0/tilesets/CCCC.json",
        "/v1/planets/0/tilesets/CCCC.json?roughness=0.5", "/v1/planets/0/tileset.json"}) {
    const Response plain = Fetch(port(), target);
    const std::string versioned_target =
        target + (target.find('?') == std::string::npos ? "?" : "&") + v;
    const Response versioned = Fetch(port(), versioned_target);
    ASSERT_EQ(plain.result_int(), 200u) << target;
    ASSERT_EQ(versioned.result_int(), 200u) << versioned_target << versioned.body();
    EXPECT_EQ(versioned.body(), plain.body()) << target;
    EXPECT_EQ(HeaderOf(versioned, "ETag"), HeaderOf(plain, "ETag")) << target;
  }
  // Elsewhere in the query it redirects to the end; the resource is unchanged.
  const std::pair<std::string, std::string> redirects[] = {
      {"/v1/planets/0/tiles/C.glb?" + v + "&depth=6&skirts=1",
       "/v1/planets/0/tiles/C.glb?depth=6&skirts=1&" + v},
      {"/v1/planets/0/tiles/C.glb?skirts=1&" + v,
       "/v1/planets/0/tiles/C.glb?depth=6&skirts=1&" + v},
      {"/v1/planets/0/tilesets/CCCC.json?" + v + "&variance=0.2",
       "/v1/planets/0/tilesets/CCCC.json?variance=0.2&" + v},
      {"/v1/planets/0/tileset.json?radius=1000&" + v,
       "/v1/planets/0/tileset.json?radius=1000.0&" + v},
  };
  for (const auto& [from, to] : redirects) {
    const Response r = Fetch(port(), from);
    EXPECT_EQ(r.result_int(), 301u) << from;
    EXPECT_EQ(HeaderOf(r, "Location"), to) << from;
  }
  // Another version is not served; `v` twice, or on a resource outside tilesets, is malformed.
  const std::pair<std::string, unsigned> errors[] = {
      {"/v1/planets/0/tiles/C.glb?depth=6&skirts=1&v=tileset0", 404},
      {"/v1/planets/0/tilesets/CCCC.json?v=", 404},
      {"/v1/planets/0/tileset.json?" + v + "&" + v, 400},
      {"/v1/planets/0?" + v, 400},
      {"/v1/planets/0/neighbors/CC?" + v, 400},
  };
  for (const auto& [target, status] : errors) {
    const Response r = Fetch(port(), target);
    EXPECT_EQ(r.result_int(), status) << target;
    EXPECT_TRUE(Json::parse(r.body(), nullptr, false)["error"]["code"].is_string()) << target;
  }
}

TEST_F(TilesetRouteTest, NonCanonicalSpellingsRedirect) {
  const std::pair<const char*, const char*> cases[] = {
      {"/v1/planets/0/tileset.json?radius=6371000", "/v1/planets/0/tileset.json"},
      {"/v1/planets/0/tileset.json?radius=1000", "/v1/planets/0/tileset.json?radius=1000.0"},
      {"/v1/planets/0/tileset.json?water=0.25&roughness=0.5",
       "/v1/planets/0/tileset.json?roughness=0.5&water=0.25"},
      {"/v1/planets/0/tileset.json?", "/v1/planets/0/tileset.json"},
      {"/v1/planets/00/tilesets/CCCC.json", "/v1/planets/0/tilesets/CCCC.json"},
      {"/v1/planets/0/tilesets/CCCC.json?variance=0.1", "/v1/planets/0/tilesets/CCCC.json"},
      {"/v1/planets/0/tileset.json?detail_level=0", "/v1/planets/0/tileset.json"},
      {"/v1/planets/0/tilesets/CCCC.json?detail_roughness=0.4&detail_level=9",
       "/v1/planets/0/tilesets/CCCC.json?detail_level=9"},
  };
  for (const auto& [from, to] : cases) {
    const Response r = Fetch(port(), from);
    EXPECT_EQ(r.result_int(), 301u) << from;
    EXPECT_EQ(HeaderOf(r, "Location"), to) << from;
  }
}

TEST_F(TilesetRouteTest, MalformedTargetsAreErrorsThatDoNotEchoTheInput) {
  const std::pair<const char*, unsigned> cases[] = {
      {"/v1/planets/0/tileset.json?radius=0.0", 400},
      {"/v1/planets/0/tileset.json?radius=-1.0", 400},
      {"/v1/planets/0/tileset.json?radius=nan", 400},
      {"/v1/planets/0/tileset.json?radius=1e13", 400},
      {"/v1/planets/0/tileset.json?radius=big", 400},
      {"/v1/planets/0/tileset.json?depth=6", 400},
      {"/v1/planets/0/tileset.json?radius=1.0&radius=2.0", 400},
      {"/v1/planets/x/tileset.json", 400},
      {"/v1/planets/0/tileset.json?roughness=2.0", 400},
      {"/v1/planets/0/tileset.json?detail_roughness=0.5", 400},  // needs detail_level
      {"/v1/planets/0/tilesets/CCCC.json?detail_level=31", 400},
      {"/v1/planets/0/tilesets/CCCC.json?radius=1.0", 400},
      {"/v1/planets/0/tilesets/CXCC.json", 400},
      {"/v1/planets/0/tilesets/root.json", 400},
      {"/v1/planets/0/tilesets/.json", 400},
      {"/v1/planets/0/tilesets/CCCC.glb", 400},
      {"/v1/planets/0/tilesets/CC%43C.json", 400},
      {"/v1/planets/0/tilesets/CCC.json", 404},
      {"/v1/planets/0/tilesets/CCCCCCCCCCCCCCCCCCCCCCCCCCCC.json", 404},  // level 28 > 24
      {"/v1/planets/0/tilesets/CCCC.json/x", 404},
  };
  for (const auto& [target, status] : cases) {
    const Response r = Fetch(port(), target);
    EXPECT_EQ(r.result_int(), status) << target;
    const Json j = Json::parse(r.body(), nullptr, false);
    ASSERT_TRUE(j.is_object()) << target;
    EXPECT_TRUE(j["error"]["code"].is_string()) << target;
    EXPECT_EQ(j["error"]["message"].get<std::string>().find("CXCC"), std::string::npos);
    EXPECT_EQ(HeaderOf(r, "Cache-Control"), "no-store") << target;
  }
}

TEST_F(TilesetRouteTest, EtagRevalidatesAndGzipIsItsOwnRepresentation) {
  const char* target = "/v1/planets/0/tilesets/CTLR.json";
  const Response plain = Fetch(port(), target);
  ASSERT_EQ(plain.result_int(), 200u);
  const std::string etag = HeaderOf(plain, "ETag");
  EXPECT_NE(HeaderOf(plain, "Vary").find("Accept-Encoding"), std::string::npos);
  const Response gz = Fetch(port(), target, {{"Accept-Encoding", "gzip"}});
  ASSERT_EQ(gz.result_int(), 200u);
  EXPECT_EQ(HeaderOf(gz, "Content-Encoding"), "gzip");
  EXPECT_LT(gz.body().size(), plain.body().size());
  EXPECT_EQ(Gunzip(gz.body()), plain.body());
  EXPECT_NE(HeaderOf(gz, "ETag"), etag);
  for (const std::string& tag : {etag, HeaderOf(gz, "ETag")}) {
    const Response r = Fetch(port(), target, {{"If-None-Match", tag}});
    EXPECT_EQ(r.result_int(), 304u) << tag;
    EXPECT_EQ(HeaderOf(r, "ETag"), tag);
    EXPECT_TRUE(r.body().empty());
  }
  EXPECT_EQ(Fetch(port(), target, {{"If-None-Match", "\"0123456789abcdef\""}}).result_int(), 200u);
  // Another planet, another ETag.
  EXPECT_NE(HeaderOf(Fetch(port(), "/v1/planets/1/tilesets/CTLR.json"), "ETag"), etag);
  const Response head = Fetch(port(), target, {}, "HEAD");
  EXPECT_EQ(head.result_int(), 200u);
  EXPECT_TRUE(head.body().empty());
  EXPECT_EQ(HeaderOf(head, "Content-Length"), std::to_string(plain.body().size()));
}

}  // namespace
}  // namespace planet::server::testing
