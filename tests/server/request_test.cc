// The URL grammar as a pure function: what parses, what is refused (and how), the canonical
// spelling of every resource and the ETags derived from it.
#include "request.h"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <string>

namespace planet::server {
namespace {

using generator::StatusCode;

TEST(ParseTarget, AcceptsCanonicalTargets) {
  const struct {
    const char* target;
    Route route;
  } cases[] = {
      {"/v1/planets/0", Route::kPlanet},
      {"/v1/planets/18446744073709551615", Route::kPlanet},
      {"/v1/planets/7?roughness=0.7", Route::kPlanet},
      {"/v1/planets/7?roughness=0.7&variance=0.2&water=0.5", Route::kPlanet},
      {"/v1/planets/7?water=0.0", Route::kPlanet},
      {"/v1/planets/7?water=1.0", Route::kPlanet},
      {"/v1/planets/7/tiles/root.glb?depth=6", Route::kTile},
      {"/v1/planets/7/tiles/CC.drc?depth=4", Route::kTile},
      {"/v1/planets/7/tiles/LTCR.fpt?depth=8&skirts=1", Route::kTile},
      {"/v1/planets/7/tiles/C.glb?depth=0", Route::kTile},
      {"/v1/planets/7/tiles/root.fpt?depth=1&roughness=0.5&water=0.25", Route::kTile},
      {"/v1/planets/7/tiles/CCCCCCCCCCCCCCCCCCCCCCCCCCCCCC.glb?depth=0", Route::kTile},
      {"/v1/planets/7/tiles/CCCCCCCCCCCCCCCCCCCCCC.glb?depth=8", Route::kTile},
      {"/v1/planets/7/neighbors/C", Route::kNeighbors},
      {"/v1/planets/7/neighbors/LTCRLTCR", Route::kNeighbors},
      {"/healthz", Route::kHealth},
      {"/metrics", Route::kMetrics},
      {"/", Route::kStatic},
      {"/index.html", Route::kStatic},
      {"/js/app.js?v=3", Route::kStatic},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.target);
    auto parsed = ParseTarget(c.target);
    ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
    EXPECT_EQ(parsed->route, c.route);
    EXPECT_TRUE(parsed->is_canonical);
    if (c.route != Route::kStatic) {
      EXPECT_EQ(parsed->canonical, c.target);
    }
  }
}

TEST(ParseTarget, ReadsTheTileKey) {
  auto parsed =
      ParseTarget("/v1/planets/42/tiles/LTC.fpt?depth=3&roughness=0.5&skirts=1&variance=0.2");
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  const TileKey& key = parsed->tile;
  EXPECT_EQ(key.planet.params.seed, 42u);
  EXPECT_EQ(key.planet.params.roughness, 0.5);
  EXPECT_EQ(key.planet.params.variance, 0.2);
  EXPECT_EQ(key.planet.water_fraction, proto::kDefaultWaterFraction);
  EXPECT_EQ(key.path.ToString(), "LTC");
  EXPECT_EQ(key.depth, 3);
  EXPECT_EQ(key.format, proto::Format::kFpt);
  EXPECT_TRUE(key.skirts);
  EXPECT_EQ(parsed->planet, key.planet);
}

TEST(ParseTarget, EquivalentSpellingsNameTheCanonicalTarget) {
  const struct {
    const char* target;
    const char* canonical;
  } cases[] = {
      {"/v1/planets/007", "/v1/planets/7"},
      {"/v1/planets/7?", "/v1/planets/7"},
      {"/v1/planets/7?roughness=0.65", "/v1/planets/7"},
      {"/v1/planets/7?roughness=0.650", "/v1/planets/7"},
      {"/v1/planets/7?roughness=0.70", "/v1/planets/7?roughness=0.7"},
      {"/v1/planets/7?roughness=7e-1", "/v1/planets/7?roughness=0.7"},
      {"/v1/planets/7?water=0.5&roughness=0.7", "/v1/planets/7?roughness=0.7&water=0.5"},
      {"/v1/planets/7?variance=0.1&water=0.71113", "/v1/planets/7"},
      {"/v1/planets/7?water=1", "/v1/planets/7?water=1.0"},
      {"/v1/planets/7?water=-0.0", "/v1/planets/7?water=0.0"},
      {"/v1/planets/7/tiles/C.glb", "/v1/planets/7/tiles/C.glb?depth=6"},
      {"/v1/planets/7/tiles/C.glb?depth=04", "/v1/planets/7/tiles/C.glb?depth=4"},
      {"/v1/planets/7/tiles/C.glb?skirts=0", "/v1/planets/7/tiles/C.glb?depth=6"},
      {"/v1/planets/7/tiles/C.glb?depth=5&skirts=0", "/v1/planets/7/tiles/C.glb?depth=5"},
      {"/v1/planets/7/tiles/C.glb?skirts=1&depth=4", "/v1/planets/7/tiles/C.glb?depth=4&skirts=1"},
      {"/v1/planets/7/tiles/C.glb?water=0.5&depth=4",
       "/v1/planets/7/tiles/C.glb?depth=4&water=0.5"},
      {"/v1/planets/7/tiles/C.drc?variance=1e-1", "/v1/planets/7/tiles/C.drc?depth=6"},
      {"/v1/planets/07/tiles/root.fpt?depth=6&roughness=0.65",
       "/v1/planets/7/tiles/root.fpt?depth=6"},
      {"/healthz?", "/healthz"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.target);
    auto parsed = ParseTarget(c.target);
    ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
    EXPECT_FALSE(parsed->is_canonical);
    EXPECT_EQ(parsed->canonical, c.canonical);
    // The canonical target means the same resource, and is canonical itself.
    auto again = ParseTarget(parsed->canonical);
    ASSERT_TRUE(again.ok());
    EXPECT_TRUE(again->is_canonical);
    EXPECT_EQ(again->canonical, c.canonical);
    EXPECT_EQ(again->tile, parsed->tile);
    EXPECT_EQ(again->planet, parsed->planet);
  }
}

TEST(ParseTarget, RefusesBadTargetsWithoutRepeatingThem) {
  const struct {
    std::string target;
    StatusCode code;
  } cases[] = {
      {"", StatusCode::kInvalidArgument},
      {"v1/planets/0", StatusCode::kInvalidArgument},
      {"http://example.com/v1/planets/0", StatusCode::kInvalidArgument},
      {"/v1/planets/0 ZZQQ", StatusCode::kInvalidArgument},
      {"/v1/planets/\x7fZZQQ", StatusCode::kInvalidArgument},
      {std::string("/v1/planets/0\0ZZQQ", 18), StatusCode::kInvalidArgument},
      {"/v1/planets/ZZQQ", StatusCode::kInvalidArgument},
      {"/v1/planets/", StatusCode::kInvalidArgument},
      {"/v1/planets/-1", StatusCode::kInvalidArgument},
      {"/v1/planets/+1", StatusCode::kInvalidArgument},
      {"/v1/planets/18446744073709551616", StatusCode::kInvalidArgument},
      {"/v1/planets/0?roughness=0", StatusCode::kInvalidArgument},
      {"/v1/planets/0?roughness=1.5", StatusCode::kInvalidArgument},
      {"/v1/planets/0?roughness=nan", StatusCode::kInvalidArgument},
      {"/v1/planets/0?roughness=inf", StatusCode::kInvalidArgument},
      {"/v1/planets/0?roughness=0x1p-1", StatusCode::kInvalidArgument},
      {"/v1/planets/0?roughness=+0.5", StatusCode::kInvalidArgument},
      {"/v1/planets/0?roughness=1e999", StatusCode::kInvalidArgument},
      {"/v1/planets/0?roughness=ZZQQ", StatusCode::kInvalidArgument},
      {"/v1/planets/0?roughness=", StatusCode::kInvalidArgument},
      {"/v1/planets/0?roughness", StatusCode::kInvalidArgument},
      {"/v1/planets/0?=1", StatusCode::kInvalidArgument},
      {"/v1/planets/0?&", StatusCode::kInvalidArgument},
      {"/v1/planets/0?variance=0", StatusCode::kInvalidArgument},
      {"/v1/planets/0?variance=-0.5", StatusCode::kInvalidArgument},
      {"/v1/planets/0?water=1.5", StatusCode::kOutOfRange},
      {"/v1/planets/0?water=-0.1", StatusCode::kOutOfRange},
      {"/v1/planets/0?water=nan", StatusCode::kOutOfRange},
      {"/v1/planets/0?ZZQQ=1", StatusCode::kInvalidArgument},
      {"/v1/planets/0?depth=4", StatusCode::kInvalidArgument},
      {"/v1/planets/0?roughness=0.7&roughness=0.7", StatusCode::kInvalidArgument},
      {"/v1/planets/0/tiles/ZZQQ.glb", StatusCode::kInvalidArgument},
      {"/v1/planets/0/tiles/cc.glb", StatusCode::kInvalidArgument},
      {"/v1/planets/0/tiles/CX.glb", StatusCode::kInvalidArgument},
      {"/v1/planets/0/tiles/C%43.glb", StatusCode::kInvalidArgument},
      {"/v1/planets/0/tiles/C%2Eglb", StatusCode::kInvalidArgument},
      {"/v1/planets/0/tiles/" + std::string(31, 'C') + ".glb?depth=0", StatusCode::kOutOfRange},
      {"/v1/planets/0/tiles/" + std::string(5000, 'C') + ".glb", StatusCode::kOutOfRange},
      {"/v1/planets/0/tiles/C.ZZQQ", StatusCode::kInvalidArgument},
      {"/v1/planets/0/tiles/C.GLB", StatusCode::kInvalidArgument},
      {"/v1/planets/0/tiles/C", StatusCode::kInvalidArgument},
      {"/v1/planets/0/tiles/.glb", StatusCode::kInvalidArgument},
      {"/v1/planets/0/tiles/root.glb?depth=0", StatusCode::kInvalidArgument},
      {"/v1/planets/0/tiles/C.glb?depth=-1", StatusCode::kOutOfRange},
      {"/v1/planets/0/tiles/C.glb?depth=1e3", StatusCode::kInvalidArgument},
      {"/v1/planets/0/tiles/C.glb?depth=4.0", StatusCode::kInvalidArgument},
      {"/v1/planets/0/tiles/C.glb?depth=99999999999999999999", StatusCode::kInvalidArgument},
      {"/v1/planets/0/tiles/C.glb?depth=9", StatusCode::kOutOfRange},
      {"/v1/planets/0/tiles/C.glb?depth=ZZQQ", StatusCode::kInvalidArgument},
      {"/v1/planets/0/tiles/" + std::string(25, 'L') + ".glb?depth=6", StatusCode::kOutOfRange},
      {"/v1/planets/0/tiles/C.glb?skirts=2", StatusCode::kInvalidArgument},
      {"/v1/planets/0/tiles/C.glb?skirts=true", StatusCode::kInvalidArgument},
      {"/v1/planets/0/tiles/root.glb?skirts=1", StatusCode::kInvalidArgument},
      {"/v1/planets/0/tiles/C.glb?ZZQQ=1", StatusCode::kInvalidArgument},
      {"/v1/planets/0/neighbors/root", StatusCode::kInvalidArgument},
      {"/v1/planets/0/neighbors/ZZQQ", StatusCode::kInvalidArgument},
      {"/v1/planets/0/neighbors/C?depth=1", StatusCode::kInvalidArgument},
      {"/healthz?ZZQQ=1", StatusCode::kInvalidArgument},
      {"/v1", StatusCode::kNotFound},
      {"/v1/", StatusCode::kNotFound},
      {"/v1/planets", StatusCode::kNotFound},
      {"/v1/planets/0/", StatusCode::kNotFound},
      {"/v1/ZZQQ/0", StatusCode::kNotFound},
      {"/v1/planets/0/ZZQQ/C", StatusCode::kNotFound},
      {"/v1/planets/0/tiles", StatusCode::kNotFound},
      {"/v1/planets/0/tiles/C.glb/ZZQQ", StatusCode::kNotFound},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.target.substr(0, 80));
    auto parsed = ParseTarget(c.target);
    ASSERT_FALSE(parsed.ok());
    EXPECT_EQ(generator::StatusCodeName(parsed.status().code()), generator::StatusCodeName(c.code))
        << parsed.status().message();
    EXPECT_FALSE(parsed.status().message().empty());
    EXPECT_EQ(parsed.status().message().find("ZZQQ"), std::string::npos);
    EXPECT_LT(parsed.status().message().size(), 200u);
  }
}

TileKey RandomKey(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> small(0, 7);
  TileKey key;
  key.planet.params.seed = rng() >> small(rng) * 8;
  if (small(rng) < 4) key.planet.params.roughness = (1 + small(rng)) / 8.0;
  if (small(rng) < 4) key.planet.params.variance = std::ldexp(1.0, -small(rng));
  if (small(rng) < 4) key.planet.water_fraction = small(rng) / 7.0;
  const int level = small(rng) * 3;
  for (int i = 0; i < level; ++i)
    key.path = key.path.child(static_cast<generator::Child>(rng() % 4));
  key.depth = key.path.is_root() ? 1 + small(rng) : small(rng) + (small(rng) > 5 ? 1 : 0);
  key.format = static_cast<proto::Format>(rng() % 3);
  key.skirts = !key.path.is_root() && small(rng) < 4;
  return key;
}

TEST(CanonicalTarget, RoundTripsEveryKey) {
  std::mt19937_64 rng(20240611);
  for (int i = 0; i < 2000; ++i) {
    const TileKey key = RandomKey(rng);
    const std::string target = CanonicalTileTarget(key);
    SCOPED_TRACE(target);
    auto parsed = ParseTarget(target);
    ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
    EXPECT_EQ(parsed->route, Route::kTile);
    EXPECT_TRUE(parsed->is_canonical);
    EXPECT_EQ(parsed->canonical, target);
    EXPECT_EQ(parsed->tile, key);

    auto planet = ParseTarget(CanonicalPlanetTarget(key.planet));
    ASSERT_TRUE(planet.ok());
    EXPECT_TRUE(planet->is_canonical);
    EXPECT_EQ(planet->planet, key.planet);
  }
}

TEST(TileEtag, IsStrongStableAndNamesOneTile) {
  TileKey key;
  key.path = *Path::FromString("CL");
  key.depth = 4;
  const std::string etag = TileEtag(key);
  ASSERT_EQ(etag.size(), 18u);
  EXPECT_EQ(etag.front(), '"');
  EXPECT_EQ(etag.back(), '"');
  EXPECT_EQ(etag.find_first_not_of("0123456789abcdef", 1), 17u);
  EXPECT_EQ(TileEtag(key), etag);

  // Equivalent spellings, one ETag.
  auto a = ParseTarget("/v1/planets/0/tiles/CL.glb?depth=4");
  auto b = ParseTarget("/v1/planets/000/tiles/CL.glb?roughness=0.650&depth=4&skirts=0");
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(TileEtag(a->tile), etag);
  EXPECT_EQ(TileEtag(b->tile), etag);

  // Any difference, another ETag.
  std::set<std::string> etags{etag};
  auto differs = [&](auto change) {
    TileKey other = key;
    change(other);
    EXPECT_TRUE(etags.insert(TileEtag(other)).second) << CanonicalTileTarget(other);
  };
  differs([](TileKey& k) { k.planet.params.seed = 1; });
  differs([](TileKey& k) { k.planet.params.roughness = 0.5; });
  differs([](TileKey& k) { k.planet.params.variance = 0.2; });
  differs([](TileKey& k) { k.planet.water_fraction = 0.5; });
  differs([](TileKey& k) { k.path = *Path::FromString("CT"); });
  differs([](TileKey& k) { k.depth = 5; });
  differs([](TileKey& k) { k.format = proto::Format::kDrc; });
  differs([](TileKey& k) { k.format = proto::Format::kFpt; });
  differs([](TileKey& k) { k.skirts = true; });
}

TEST(TileVersionedName, CarriesTheFormatAndGenerationVersions) {
  TileKey key;
  key.format = proto::Format::kFpt;
  const std::string name = TileVersionedName(key);
  EXPECT_EQ(name.rfind(CanonicalTileTarget(key), 0), 0u);
  EXPECT_NE(name.find(std::string("g").append(std::to_string(proto::kGenerationVersion))),
            std::string::npos);
  EXPECT_NE(name, TileVersionedName(TileKey{}));
}

// So that a canonical request target finds its tile without being parsed.
TEST(TileCacheKey, IsTheCanonicalTargetWhichParsesBackToTheSameKey) {
  for (const char* target :
       {"/v1/planets/0/tiles/CTRL.fpt?depth=6", "/v1/planets/7/tiles/root.glb?depth=3",
        "/v1/planets/3/tiles/CL.fpt?depth=4&detail_level=9&detail_roughness=0.3",
        "/v1/planets/12/tiles/TTT.drc?roughness=0.6&depth=5&skirts=1"}) {
    SCOPED_TRACE(target);
    auto parsed = ParseTarget(target);
    ASSERT_TRUE(parsed.ok());
    const std::string key = TileCacheKey(parsed->tile);
    EXPECT_EQ(key, CanonicalTileTarget(parsed->tile));
    auto again = ParseTarget(key);
    ASSERT_TRUE(again.ok());
    EXPECT_TRUE(again->is_canonical);
    EXPECT_TRUE(again->tile == parsed->tile);
  }
}

}  // namespace
}  // namespace planet::server
