// The fine-scale schedule's planet parameters (detail_level, detail_roughness) in the URL
// grammar, the metadata, the tiles and their ETags: accepted on every planet resource, spelled
// canonically, refused when meaningless, and part of every key.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "planet/proto/formats.h"
#include "request.h"
#include "test_client.h"

namespace planet::server::testing {
namespace {

using generator::StatusCode;
using Json = nlohmann::json;

TEST(DetailParameters, ParseIntoThePlanetKeyOnEveryPlanetRoute) {
  for (const char* target : {"/v1/planets/3?detail_level=9", "/v1/planets/3/stream?detail_level=9",
                             "/v1/planets/3/tiles/CL.fpt?depth=4&detail_level=9"}) {
    SCOPED_TRACE(target);
    auto parsed = ParseTarget(target);
    ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
    EXPECT_TRUE(parsed->is_canonical);
    EXPECT_EQ(parsed->planet.params.detail_level, 9);
    EXPECT_EQ(parsed->planet.params.detail_roughness, generator::kDefaultDetailRoughness);
  }
  auto tile = ParseTarget(
      "/v1/planets/3/tiles/CL.glb?depth=4&detail_level=12&detail_roughness=0.3&roughness=0.7");
  ASSERT_TRUE(tile.ok()) << tile.status().ToString();
  EXPECT_TRUE(tile->is_canonical);
  EXPECT_EQ(tile->tile.planet.params.detail_level, 12);
  EXPECT_EQ(tile->tile.planet.params.detail_roughness, 0.3);
}

TEST(DetailParameters, EquivalentSpellingsRedirectToOneCanonicalTarget) {
  const struct {
    const char* target;
    const char* canonical;
  } cases[] = {
      {"/v1/planets/3?detail_level=0", "/v1/planets/3"},
      {"/v1/planets/3?detail_level=09", "/v1/planets/3?detail_level=9"},
      {"/v1/planets/3?detail_roughness=0.40&detail_level=9", "/v1/planets/3?detail_level=9"},
      {"/v1/planets/3?detail_roughness=3e-1&detail_level=9",
       "/v1/planets/3?detail_level=9&detail_roughness=0.3"},
      {"/v1/planets/3?water=0.5&detail_level=9", "/v1/planets/3?detail_level=9&water=0.5"},
      {"/v1/planets/3/tiles/C.glb?detail_level=9&depth=4",
       "/v1/planets/3/tiles/C.glb?depth=4&detail_level=9"},
      {"/v1/planets/3/tiles/C.glb?skirts=1&detail_roughness=1&detail_level=30&depth=2",
       "/v1/planets/3/tiles/C.glb?depth=2&detail_level=30&detail_roughness=1.0&skirts=1"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.target);
    auto parsed = ParseTarget(c.target);
    ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
    EXPECT_FALSE(parsed->is_canonical);
    EXPECT_EQ(parsed->canonical, c.canonical);
    auto again = ParseTarget(parsed->canonical);
    ASSERT_TRUE(again.ok());
    EXPECT_TRUE(again->is_canonical);
    EXPECT_EQ(again->planet, parsed->planet);
    EXPECT_EQ(again->tile, parsed->tile);
  }
}

TEST(DetailParameters, MalformedOrMeaninglessValuesAreRefused) {
  const struct {
    const char* target;
    StatusCode code;
  } cases[] = {
      {"/v1/planets/0?detail_roughness=0.3", StatusCode::kInvalidArgument},  // no level
      {"/v1/planets/0?detail_level=0&detail_roughness=0.3", StatusCode::kInvalidArgument},
      {"/v1/planets/0?detail_level=31", StatusCode::kOutOfRange},
      {"/v1/planets/0?detail_level=-1", StatusCode::kOutOfRange},
      {"/v1/planets/0?detail_level=1.5", StatusCode::kInvalidArgument},
      {"/v1/planets/0?detail_level=ZZQQ", StatusCode::kInvalidArgument},
      {"/v1/planets/0?detail_level=", StatusCode::kInvalidArgument},
      {"/v1/planets/0?detail_level=9&detail_roughness=0", StatusCode::kInvalidArgument},
      {"/v1/planets/0?detail_level=9&detail_roughness=1.5", StatusCode::kInvalidArgument},
      {"/v1/planets/0?detail_level=9&detail_roughness=nan", StatusCode::kInvalidArgument},
      {"/v1/planets/0?detail_level=9&detail_level=9", StatusCode::kInvalidArgument},
      {"/v1/planets/0/neighbors/CC?detail_level=9", StatusCode::kInvalidArgument},
      {"/v1/planets/0/tiles/C.glb?detail_roughness=0.3", StatusCode::kInvalidArgument},
      {"/v1/planets/0/stream?detail_level=99", StatusCode::kOutOfRange},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.target);
    auto parsed = ParseTarget(c.target);
    ASSERT_FALSE(parsed.ok());
    EXPECT_EQ(parsed.status().code(), c.code) << parsed.status().ToString();
    EXPECT_EQ(parsed.status().message().find("ZZQQ"), std::string::npos);
  }
}

TEST(DetailParameters, ArePartOfEveryTileKeyAndEtag) {
  auto plain = ParseTarget("/v1/planets/3/tiles/CL.fpt?depth=4");
  auto ground = ParseTarget("/v1/planets/3/tiles/CL.fpt?depth=4&detail_level=9");
  auto other =
      ParseTarget("/v1/planets/3/tiles/CL.fpt?depth=4&detail_level=9&detail_roughness=0.3");
  ASSERT_TRUE(plain.ok() && ground.ok() && other.ok());
  EXPECT_FALSE(plain->tile == ground->tile);
  EXPECT_FALSE(ground->tile == other->tile);
  EXPECT_NE(TileEtag(plain->tile), TileEtag(ground->tile));
  EXPECT_NE(TileEtag(ground->tile), TileEtag(other->tile));
  EXPECT_NE(TileCacheKey(ground->tile), TileCacheKey(other->tile));
  // The schedule's fpt tiles are format version 2, and the versioned name (the ETag's) says so.
  EXPECT_NE(TileVersionedName(ground->tile).find("#f2"), std::string::npos);
  EXPECT_NE(TileVersionedName(plain->tile).find("#f1"), std::string::npos);
}

class DetailApiTest : public SharedServerTest<DetailApiTest> {};

TEST_F(DetailApiTest, MetadataNamesTheScheduleAndItsTemplatesCarryIt) {
  const Response r = Fetch(port(), "/v1/planets/4?detail_level=9&detail_roughness=0.3");
  ASSERT_EQ(r.result_int(), 200u) << r.body();
  const Json j = Json::parse(r.body());
  EXPECT_EQ(j["detail_level"], 9);
  EXPECT_EQ(j["detail_roughness"].get<double>(), 0.3);
  EXPECT_EQ(j["format_versions"]["fpt"], proto::kFptDetailFormatVersion);
  EXPECT_EQ(j["urls"]["planet"], "/v1/planets/4?detail_level=9&detail_roughness=0.3");
  EXPECT_EQ(
      j["urls"]["tile"],
      "/v1/planets/4/tiles/{path}.{format}?depth={depth}&detail_level=9&detail_roughness=0.3");
  // Without the schedule: detail_level 0 and no detail_roughness at all.
  const Json plain = Json::parse(Fetch(port(), "/v1/planets/4").body());
  EXPECT_EQ(plain["detail_level"], 0);
  EXPECT_FALSE(plain.contains("detail_roughness"));
  EXPECT_EQ(plain["format_versions"]["fpt"], proto::kFptFormatVersion);
  // Levels up to 9 are the same planet, so the heights measured there agree.
  EXPECT_EQ(Json::parse(Fetch(port(), "/v1/planets/4?detail_level=9").body())["sea_level"],
            plain["sea_level"]);
}

TEST_F(DetailApiTest, TilesAreTheSchedulesPlanetInEveryFormat) {
  for (const char* format : {"glb", "drc", "fpt"}) {
    const std::string target =
        std::string("/v1/planets/4/tiles/CLT.") + format + "?depth=4&detail_level=2&skirts=1";
    SCOPED_TRACE(target);
    const Response r = Fetch(port(), target);
    ASSERT_EQ(r.result_int(), 200u) << r.body();
    auto decoded = proto::Decode(r.body());
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    EXPECT_EQ(decoded->facts.planet.params.detail_level, 2);
    EXPECT_EQ(decoded->facts.planet.params.detail_roughness, generator::kDefaultDetailRoughness);
    // Served bytes are what the encoder makes of the schedule's planet.
    auto parsed = ParseTarget(target);
    ASSERT_TRUE(parsed.ok());
    auto info =
        proto::MakePlanetInfo(parsed->tile.planet.params, parsed->tile.planet.water_fraction);
    ASSERT_TRUE(info.ok());
    auto tile = proto::BuildTile(*info, parsed->tile.path, parsed->tile.depth, true);
    ASSERT_TRUE(tile.ok());
    auto expected = proto::Encode(*tile, parsed->tile.format);
    ASSERT_TRUE(expected.ok());
    EXPECT_TRUE(r.body() == *expected);
    EXPECT_EQ(HeaderOf(r, "X-Planet-Format-Version"), std::string(format) == "fpt" ? "2" : "1");
  }
}

}  // namespace
}  // namespace planet::server::testing
