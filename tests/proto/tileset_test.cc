#include "planet/proto/tileset.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "planet/generator/bounds.h"
#include "planet/proto/tile.h"

namespace planet::proto {
namespace {

using generator::Path;
using Json = nlohmann::json;

generator::Planet Fig9Planet() { return *generator::Planet::Create({0, 0.65, 0.1}); }

Path P(const char* text) { return *Path::FromString(text); }

const TilesetLinks kLinks{"tiles/{path}.glb?depth=6&skirts=1", "tiles/root.glb?depth=6",
                          "tilesets/{path}.json"};

Json Build(Path top, bool entry, const TilesetOptions& options = {}) {
  auto text = BuildTilesetJson(Fig9Planet(), top, entry, options, kLinks);
  EXPECT_TRUE(text.ok()) << text.status().message();
  return text.ok() ? Json::parse(*text) : Json();
}

// Calls `visit(tile, level)` for every tile of a file, depth first from the root at `level`.
void Walk(const Json& tile, int level, const std::function<void(const Json&, int)>& visit) {
  visit(tile, level);
  if (tile.contains("children")) {
    for (const Json& child : tile["children"]) Walk(child, level + 1, visit);
  }
}

bool IsFileLink(const Json& tile) {
  const std::string uri = tile["content"]["uri"];
  return uri.find(".json") != std::string::npos;
}

TEST(Tileset, EntryFileIsA3dTiles11TilesetWithRootTransformScalingToTheRadius) {
  TilesetOptions options;
  options.radius_metres = 1000;
  const Json tileset = Build(Path(), true, options);
  EXPECT_EQ(tileset["asset"]["version"], "1.1");
  const Json& root = tileset["root"];
  EXPECT_EQ(root["refine"], "REPLACE");
  const std::vector<double> transform = root["transform"];
  ASSERT_EQ(transform.size(), 16u);
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(transform[i], i == 15 ? 1.0 : (i % 5 == 0 ? 1000.0 : 0.0)) << i;
  }
  EXPECT_EQ(root["content"]["uri"], "tiles/root.glb?depth=6");
  // The whole planet's sphere: about the origin, every vertex inside.
  const std::vector<double> sphere = root["boundingVolume"]["sphere"];
  EXPECT_EQ(sphere[0], 0.0);
  EXPECT_EQ(sphere[1], 0.0);
  EXPECT_EQ(sphere[2], 0.0);
  EXPECT_GE(sphere[3], generator::ComputeNodeBounds(Fig9Planet(), Path()).max_radius);
  EXPECT_GE(tileset["geometricError"].get<double>(), root["geometricError"].get<double>());
}

TEST(Tileset, FileHoldsLevelsPerFileLevelsOfContentThenLinksToFurtherFiles) {
  const Json tileset = Build(Path(), true);
  int content = 0, links = 0;
  Walk(tileset["root"], 0, [&](const Json& tile, int level) {
    if (level < kTilesetLevelsPerFile) {
      ++content;
      EXPECT_FALSE(IsFileLink(tile));
      EXPECT_EQ(tile["children"].size(), 4u);
    } else {
      ++links;
      EXPECT_EQ(level, kTilesetLevelsPerFile);
      EXPECT_TRUE(IsFileLink(tile));
      EXPECT_FALSE(tile.contains("children"));
    }
  });
  EXPECT_EQ(content, 1 + 4 + 16 + 64);
  EXPECT_EQ(links, 256);
}

TEST(Tileset, UrisAreRelativeAndNameTheNodesInPathOrder) {
  const Json entry = Build(Path(), true);
  const std::vector<Json> children = entry["root"]["children"];
  EXPECT_EQ(children[0]["content"]["uri"], "tiles/L.glb?depth=6&skirts=1");
  EXPECT_EQ(children[3]["content"]["uri"], "tiles/R.glb?depth=6&skirts=1");
  EXPECT_EQ(children[2]["children"][1]["children"][0]["children"][3]["content"]["uri"],
            "tilesets/CTLR.json");
  // In tilesets/, everything is one folder up.
  const Json external = Build(P("CTLR"), false);
  EXPECT_FALSE(external["root"].contains("transform"));
  EXPECT_EQ(external["root"]["refine"], "REPLACE");
  EXPECT_EQ(external["root"]["content"]["uri"], "../tiles/CTLR.glb?depth=6&skirts=1");
  Walk(external["root"], 4, [](const Json& tile, int) {
    const std::string uri = tile["content"]["uri"];
    EXPECT_EQ(uri.substr(0, 3), "../");
    EXPECT_EQ(uri.find("//"), std::string::npos);
  });
}

TEST(Tileset, EveryFileStaysBelowAFewHundredKilobytes) {
  for (const Path top : {Path(), P("C"), P("CTLR"), P("RRRRRRRR"), P("LLLLLLLLLLLLLLLLLLLL")}) {
    auto text = BuildTilesetJson(Fig9Planet(), top, top.is_root(), {}, kLinks);
    ASSERT_TRUE(text.ok());
    EXPECT_LT(text->size(), size_t{300} << 10) << top.ToString();
    EXPECT_GT(text->size(), size_t{1} << 10);
  }
}

TEST(Tileset, GeometricErrorIsTheTilesLeafErrorAndShrinksFromParentToChild) {
  const generator::Planet planet = Fig9Planet();
  const Json tileset = Build(Path(), true);
  std::function<void(const Json&, int)> check = [&](const Json& tile, int level) {
    if (!tile.contains("children")) return;
    for (const Json& child : tile["children"]) {
      EXPECT_LT(child["geometricError"].get<double>(), tile["geometricError"].get<double>());
      EXPECT_EQ(child["geometricError"].get<double>(), LeafGeometricError(planet, level + 1 + 6));
      check(child, level + 1);
    }
  };
  check(tileset["root"], 0);
  // The tile's own fact, exactly: what the client draws is what the tile says.
  auto info = MakePlanetInfo({0, 0.65, 0.1}, kDefaultWaterFraction);
  ASSERT_TRUE(info.ok());
  auto tile = BuildTile(*info, P("C"), 6, true);
  ASSERT_TRUE(tile.ok());
  EXPECT_EQ(tileset["root"]["children"][2]["geometricError"].get<double>(),
            tile->facts.geometric_error);
}

// Every vertex of a tile (skirts included), turned z-up, lies in the tile's bounding sphere.
TEST(Tileset, BoundingSpheresContainTheirTilesVerticesInTheZUpFrame) {
  auto info = MakePlanetInfo({0, 0.65, 0.1}, kDefaultWaterFraction);
  ASSERT_TRUE(info.ok());
  TilesetOptions options;
  options.tile_depth = 4;
  for (const char* text : {"", "L", "CT", "RRL", "CTLR", "TTTTT"}) {
    const Path node = P(text);
    const Json file = Build(node, node.is_root(), options);
    const std::vector<double> s = file["root"]["boundingVolume"]["sphere"];
    auto tile = BuildTile(*info, node, options.tile_depth, !node.is_root());
    ASSERT_TRUE(tile.ok());
    for (const generator::Vertex& v : tile->vertices) {
      const double x = v.x, y = -v.z, z = v.y;
      const double d = std::hypot(x - s[0], y - s[1], z - s[2]);
      ASSERT_LE(d, s[3]) << text;
    }
  }
}

TEST(Tileset, DeepestFileEndsAtMaxNodeLevel) {
  TilesetOptions options;
  options.max_node_level = 6;
  const Json file = Build(P("CCCC"), false, options);
  int deepest = 0;
  Walk(file["root"], 4, [&](const Json& tile, int level) {
    deepest = std::max(deepest, level);
    EXPECT_FALSE(IsFileLink(tile));
  });
  EXPECT_EQ(deepest, 6);
  auto too_deep = BuildTilesetJson(Fig9Planet(), P("CCCCCCC"), false, options, kLinks);
  EXPECT_EQ(too_deep.status().code(), generator::StatusCode::kOutOfRange);
}

TEST(Tileset, StartsTilesetFileEveryLevelsPerFileBelowTheEntry) {
  const TilesetOptions options;
  EXPECT_TRUE(StartsTilesetFile(Path(), Path(), options));
  EXPECT_TRUE(StartsTilesetFile(Path(), P("CTLR"), options));
  EXPECT_FALSE(StartsTilesetFile(Path(), P("CTL"), options));
  EXPECT_TRUE(StartsTilesetFile(P("C"), P("CTLRL"), options));
  EXPECT_FALSE(StartsTilesetFile(P("C"), P("CTLR"), options));
  EXPECT_FALSE(StartsTilesetFile(Path(), P("CCCCCCCCCCCCCCCCCCCCCCCCCCCC"), options));  // 28 > 24
}

TEST(Tileset, RejectsBadOptionsAndLinksThatNeedEscaping) {
  const generator::Planet planet = Fig9Planet();
  for (double radius : {0.0, -1.0, std::numeric_limits<double>::infinity(),
                        std::numeric_limits<double>::quiet_NaN()}) {
    TilesetOptions options;
    options.radius_metres = radius;
    EXPECT_EQ(BuildTilesetJson(planet, Path(), true, options, kLinks).status().code(),
              generator::StatusCode::kInvalidArgument);
  }
  TilesetOptions deep;
  deep.max_node_level = 25;  // 25 + 6 > 30
  EXPECT_FALSE(BuildTilesetJson(planet, Path(), true, deep, kLinks).ok());
  TilesetOptions no_levels;
  no_levels.levels_per_file = 0;
  EXPECT_FALSE(BuildTilesetJson(planet, Path(), true, no_levels, kLinks).ok());
  for (const char* bad : {"tiles/{path}\".glb", "tiles\\{path}.glb", "tiles/\n{path}.glb"}) {
    TilesetLinks links = kLinks;
    links.tile = bad;
    EXPECT_EQ(BuildTilesetJson(planet, Path(), true, {}, links).status().code(),
              generator::StatusCode::kInvalidArgument);
  }
}

TEST(Tileset, FillPathTemplateReplacesEveryPlaceholder) {
  EXPECT_EQ(FillPathTemplate("a/{path}.json?p={path}", P("CT")), "a/CT.json?p=CT");
  EXPECT_EQ(FillPathTemplate("{path}", Path()), "root");
  EXPECT_EQ(FillPathTemplate("none", P("C")), "none");
}

TEST(Tileset, SameInputSameBytes) {
  const generator::Planet planet = Fig9Planet();
  EXPECT_EQ(*BuildTilesetJson(planet, P("RTC"), false, {}, kLinks),
            *BuildTilesetJson(planet, P("RTC"), false, {}, kLinks));
}

}  // namespace
}  // namespace planet::proto
