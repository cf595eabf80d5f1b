// The tileset files checked against the rules of the 3D Tiles 1.1 specification that a program
// can check without a client (the schema's properties, types and ranges, and the tileset-level
// rules the reference validator reports): no validator of the specification's authors is
// installable here, so these are its checks, written out.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "planet/proto/tileset.h"

namespace planet::proto {
namespace {

using generator::Path;
using Json = nlohmann::json;

// The properties 3D Tiles 1.1 defines (tileset.schema.json, asset, tile, content,
// boundingVolume); anything else is not 3D Tiles.
const std::set<std::string> kTilesetKeys = {
    "asset",    "properties",     "schema", "schemaUri",      "statistics",         "groups",
    "metadata", "geometricError", "root",   "extensionsUsed", "extensionsRequired", "extensions",
    "extras"};
const std::set<std::string> kAssetKeys = {"version", "tilesetVersion", "generator", "extensions",
                                          "extras"};
const std::set<std::string> kTileKeys = {"boundingVolume", "viewerRequestVolume",
                                         "geometricError", "refine",
                                         "transform",      "content",
                                         "contents",       "metadata",
                                         "implicitTiling", "children",
                                         "extensions",     "extras"};
const std::set<std::string> kContentKeys = {"boundingVolume", "uri",        "metadata",
                                            "group",          "extensions", "extras"};

void ExpectOnlyKeys(const Json& object, const std::set<std::string>& allowed,
                    const std::string& where) {
  ASSERT_TRUE(object.is_object()) << where;
  for (const auto& [key, value] : object.items()) {
    EXPECT_TRUE(allowed.count(key)) << where << ": " << key;
  }
}

bool FiniteNumber(const Json& value) {
  return value.is_number() && std::isfinite(value.get<double>());
}

// A tile and its subtree: types, ranges, and the tree's rules. `is_root`: the file's root tile.
void CheckTile(const Json& tile, bool is_root, bool entry, double parent_error,
               const std::string& where, int& tiles) {
  ++tiles;
  ExpectOnlyKeys(tile, kTileKeys, where);
  // geometricError: required, a number >= 0, not above the parent's (the validator's warning).
  ASSERT_TRUE(FiniteNumber(tile["geometricError"])) << where;
  const double error = tile["geometricError"];
  EXPECT_GE(error, 0.0) << where;
  EXPECT_LE(error, parent_error) << where;
  // boundingVolume: required, exactly one of box, region, sphere; a sphere is 4 numbers, r >= 0.
  const Json& volume = tile["boundingVolume"];
  ExpectOnlyKeys(volume, {"box", "region", "sphere", "extensions", "extras"}, where);
  ASSERT_TRUE(volume.contains("sphere")) << where;
  EXPECT_EQ(volume.size(), 1u) << where;
  const Json& sphere = volume["sphere"];
  ASSERT_TRUE(sphere.is_array() && sphere.size() == 4) << where;
  for (const Json& x : sphere) EXPECT_TRUE(FiniteNumber(x)) << where;
  EXPECT_GT(sphere[3].get<double>(), 0.0) << where;
  // refine: required at the root of a tileset, ADD or REPLACE wherever given.
  if (is_root) {
    EXPECT_TRUE(tile.contains("refine")) << where;
  }
  if (tile.contains("refine")) {
    EXPECT_EQ(tile["refine"], "REPLACE") << where;
  }
  // transform: 16 numbers, column-major, affine (last row 0 0 0 1); only at the entry's root.
  EXPECT_EQ(tile.contains("transform"), is_root && entry) << where;
  if (tile.contains("transform")) {
    const Json& m = tile["transform"];
    ASSERT_TRUE(m.is_array() && m.size() == 16) << where;
    for (const Json& x : m) EXPECT_TRUE(FiniteNumber(x)) << where;
    EXPECT_EQ(m[3], 0.0);
    EXPECT_EQ(m[7], 0.0);
    EXPECT_EQ(m[11], 0.0);
    EXPECT_EQ(m[15], 1.0);
  }
  // content: a non-empty relative URI (no scheme, not absolute, no backslash).
  ASSERT_TRUE(tile.contains("content")) << where;
  ExpectOnlyKeys(tile["content"], kContentKeys, where);
  const std::string uri = tile["content"]["uri"];
  EXPECT_FALSE(uri.empty()) << where;
  EXPECT_NE(uri[0], '/') << where;
  EXPECT_EQ(uri.find(':'), std::string::npos) << where;
  EXPECT_EQ(uri.find('\\'), std::string::npos) << where;
  // A tile whose content is an external tileset has no children.
  const bool external = uri.find(".json") != std::string::npos;
  if (external) {
    EXPECT_FALSE(tile.contains("children")) << where;
  }
  if (!tile.contains("children")) return;
  ASSERT_TRUE(tile["children"].is_array()) << where;
  EXPECT_FALSE(tile["children"].empty()) << where;
  for (size_t i = 0; i < tile["children"].size(); ++i) {
    CheckTile(tile["children"][i], false, entry, error, where + "/" + std::to_string(i), tiles);
  }
}

void CheckFile(const std::string& text, bool entry, const std::string& where) {
  const Json tileset = Json::parse(text);
  ExpectOnlyKeys(tileset, kTilesetKeys, where);
  ExpectOnlyKeys(tileset["asset"], kAssetKeys, where);
  EXPECT_EQ(tileset["asset"]["version"], "1.1") << where;
  EXPECT_EQ(tileset["asset"]["tilesetVersion"], TilesetVersion()) << where;
  ASSERT_TRUE(FiniteNumber(tileset["geometricError"])) << where;
  EXPECT_GE(tileset["geometricError"].get<double>(), 0.0) << where;
  int tiles = 0;
  CheckTile(tileset["root"], true, entry, tileset["geometricError"], where, tiles);
  EXPECT_GE(tiles, 1) << where;
}

TEST(TilesetRules, EveryFileFollowsThe3dTiles11Rules) {
  generator::PlanetParams detail;
  detail.detail_level = 12;
  const TilesetLinks links{"tiles/{path}.glb?depth=6&detail_level=12&skirts=1",
                           "tiles/root.glb?depth=6&detail_level=12",
                           "tilesets/{path}.json?detail_level=12"};
  for (const generator::PlanetParams& params :
       {generator::PlanetParams{}, generator::PlanetParams{7, 0.9, 0.3}, detail}) {
    const auto planet = generator::Planet::Create(params);
    ASSERT_TRUE(planet.ok());
    for (const char* top :
         {"", "CCCC", "LTCRLTCR", "RRRRRRRRRRRRRRRRRRRR", "TTTTTTTTTTTTTTTTTTTTTTTT"}) {
      const Path node = *Path::FromString(top);
      const bool entry = node.is_root();
      auto text = BuildTilesetJson(*planet, node, entry, {}, links);
      ASSERT_TRUE(text.ok()) << text.status().message();
      CheckFile(*text, entry, std::string("file ") + top);
    }
  }
}

TEST(TilesetRules, TilesetVersionIsATokenThatNeedsNoEscapingInAQuery) {
  const std::string version = TilesetVersion();
  EXPECT_FALSE(version.empty());
  for (char c : version) EXPECT_TRUE(std::isalnum(static_cast<unsigned char>(c)) || c == '-') << c;
}

}  // namespace
}  // namespace planet::proto
