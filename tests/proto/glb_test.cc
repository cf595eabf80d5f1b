// glb: round trip within the documented quantisation, precision at levels 1-30, normals shared
// across tile borders, skirts, the golden vectors, and hostile bytes (proto/spec/glb.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "golden_tile_utils.h"
#include "mesh_test_utils.h"
#include "planet/proto/formats.h"
#include "planet/proto/palette.h"

namespace planet::proto {
namespace {

using Json = nlohmann::ordered_json;

using namespace mesh_test;

DecodedTile RoundTrip(const Tile& tile) { return RoundTripWith(tile, EncodeGlb, DecodeGlb); }

// --- glb specifics. ---

uint32_t U32(const std::string& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

Json ChunkJson(const std::string& glb) { return Json::parse(glb.substr(20, U32(glb, 12))); }

// A glb with its JSON replaced (re-padded, lengths fixed), the BIN chunk kept.
std::string WithJsonText(const std::string& glb, std::string text) {
  text.resize((text.size() + 3) & ~size_t{3}, ' ');
  const std::string bin = glb.substr(20 + U32(glb, 12));
  std::string out = glb.substr(0, 12);
  const uint32_t total = static_cast<uint32_t>(12 + 8 + text.size() + bin.size());
  const uint32_t length = static_cast<uint32_t>(text.size());
  std::memcpy(out.data() + 8, &total, 4);
  out.append(reinterpret_cast<const char*>(&length), 4);
  out += "JSON" + text + bin;
  return out;
}

std::string WithJson(const std::string& glb, const Json& json) {
  return WithJsonText(glb, json.dump());
}

TEST(GlbRoundTrip, MatchesTheTileWithinQuantisation) {
  for (bool skirts : {false, true}) {
    const Tile tile = Build(DefaultPlanet(), P("CCLLL"), 4, skirts);
    ExpectRoundTrip(tile, RoundTrip(tile));
  }
  const Tile root = Build(DefaultPlanet(), Path(), 3, false);
  ExpectRoundTrip(root, RoundTrip(root));
  const Tile single = Build(Info(7, 0.8, 0.2), P("TRL"), 0, true);  // one triangle and skirts
  ExpectRoundTrip(single, RoundTrip(single));
}

TEST(GlbRoundTrip, FactsComeBackExactly) {
  const Tile tile = Build(Info(12345678901234567890ull, 0.6, 0.12), P("RTCL"), 3, true);
  const DecodedTile d = RoundTrip(tile);
  const TileFacts &a = tile.facts, &b = d.facts;
  EXPECT_EQ(b.format_version, kGlbFormatVersion);
  ExpectFactsEqual(a, b);
}

// Level 1 (the root's faces), 15 and 30 (the deepest leaves): under 1 % of the smallest edge.
TEST(GlbPrecision, VertexErrorBelowOnePercentOfTheSmallestEdge) {
  ExpectVertexErrorBelowOnePercentOfTheSmallestEdge(RoundTrip);
}

// A node and its three edge neighbours: every vertex two of them share decodes to one normal
// (and one position and height).
TEST(GlbNormals, SharedBorderVerticesDecodeToIdenticalNormals) {
  ExpectSharedBorderVerticesDecodeToIdenticalNormals(RoundTrip);
}

TEST(GlbSkirts, PresentOnlyWhenAsked) {
  const Tile without = Build(DefaultPlanet(), P("CCLLL"), 3, false);
  const Tile with = Build(DefaultPlanet(), P("CCLLL"), 3, true);
  const DecodedTile a = RoundTrip(without), b = RoundTrip(with);
  EXPECT_FALSE(a.facts.skirts);
  EXPECT_EQ(a.skirt_vertex_begin, a.positions.size());
  EXPECT_EQ(a.skirt_triangle_begin, a.triangles.size());
  EXPECT_TRUE(b.facts.skirts);
  EXPECT_EQ(b.positions.size() - b.skirt_vertex_begin, 3u * 8);
  EXPECT_EQ(b.triangles.size() - b.skirt_triangle_begin, 6u * 8);
  EXPECT_TRUE(ChunkJson(*EncodeGlb(with))["asset"]["extras"]["skirts"].get<bool>());
}

TEST(GlbContainer, LayoutAndJson) {
  const Tile tile = Build(DefaultPlanet(), P("CCLLL"), 3, false);
  const std::string glb = *EncodeGlb(tile);
  ASSERT_GE(glb.size(), 28u);
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  EXPECT_EQ(U32(glb, 4), 2u);
  EXPECT_EQ(U32(glb, 8), glb.size());
  EXPECT_EQ(glb.substr(16, 4), "JSON");
  EXPECT_EQ(U32(glb, 12) % 4, 0u);
  const size_t bin = 20 + U32(glb, 12);
  EXPECT_EQ(glb.substr(bin + 4, 4), std::string("BIN\0", 4));
  EXPECT_EQ(bin + 8 + U32(glb, bin), glb.size());
  EXPECT_EQ(glb.substr(bin + 8, 5), "DRACO");
  const Json json = ChunkJson(glb);
  EXPECT_EQ(json["asset"]["version"], "2.0");
  EXPECT_EQ(json["extensionsRequired"], Json::array({"KHR_draco_mesh_compression"}));
  // The translation: the tile centre on the position grid.
  const double step = tile.facts.position_step;
  const Vec3 origin{std::round(tile.facts.center[0] / step) * step,
                    std::round(tile.facts.center[1] / step) * step,
                    std::round(tile.facts.center[2] / step) * step};
  EXPECT_EQ(json["nodes"][0]["translation"].get<Vec3>(), origin);
  for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(origin[k] - tile.facts.center[k]), step / 2);
  EXPECT_EQ(json["asset"]["extras"]["path"], "CCLLL");
  EXPECT_EQ(json["asset"]["extras"]["seed"], "0");
  const Json& position = json["accessors"][0];
  EXPECT_EQ(position["count"], tile.vertices.size());
  EXPECT_FALSE(position.contains("bufferView"));
  // min/max are those of the decoded positions, exactly.
  const DecodedTile d = *DecodeGlb(glb);
  for (int k = 0; k < 3; ++k) {
    float lo = INFINITY, hi = -INFINITY;
    for (const Vec3& p : d.positions) {
      lo = std::min(lo, static_cast<float>(p[k] - origin[k]));
      hi = std::max(hi, static_cast<float>(p[k] - origin[k]));
    }
    EXPECT_EQ(position["min"][k].get<float>(), lo);
    EXPECT_EQ(position["max"][k].get<float>(), hi);
  }
}

TEST(GlbHostile, MalformedJsonIsAnError) {
  const std::string glb = *EncodeGlb(Build(DefaultPlanet(), P("CCLLL"), 2, true));
  const Json good = ChunkJson(glb);
  ASSERT_TRUE(DecodeGlb(WithJson(glb, good)).ok());
  const auto expect_error = [&](const char* what, auto edit) {
    Json json = good;
    edit(json);
    auto d = DecodeGlb(WithJson(glb, json));
    EXPECT_FALSE(d.ok()) << what;
    if (!d.ok()) {
      EXPECT_EQ(d.status().code(), generator::StatusCode::kInvalidArgument) << what;
    }
  };
  expect_error("no asset", [](Json& j) { j.erase("asset"); });
  expect_error("version", [](Json& j) { j["asset"]["version"] = 2; });
  expect_error("extension", [](Json& j) { j["extensionsRequired"].push_back("EXT_other"); });
  expect_error("two nodes", [](Json& j) { j["nodes"].push_back(j["nodes"][0]); });
  expect_error("scale", [](Json& j) { j["nodes"][0]["scale"] = {1, 1, 1}; });
  expect_error("translation", [](Json& j) { j["nodes"][0]["translation"][0] = 0.5; });
  expect_error("bufferView", [](Json& j) { j["bufferViews"][0]["byteLength"] = 1u << 30; });
  expect_error("offset", [](Json& j) { j["bufferViews"][0]["byteOffset"] = 3; });
  expect_error("negative", [](Json& j) { j["bufferViews"][0]["byteOffset"] = -4; });
  expect_error("uri", [](Json& j) { j["buffers"][0]["uri"] = "x.bin"; });
  expect_error("count", [](Json& j) { j["accessors"][0]["count"] = 7; });
  expect_error("type", [](Json& j) { j["accessors"][1]["type"] = "VEC2"; });
  expect_error("accessor", [](Json& j) { j["meshes"][0]["primitives"][0]["indices"] = 99; });
  expect_error("unique id", [](Json& j) {
    j["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["attributes"]
     ["NORMAL"] = 17;
  });
  expect_error("swapped ids", [](Json& j) {
    auto& a =
        j["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["attributes"];
    std::swap(a["NORMAL"], a["POSITION"]);
  });
  expect_error("skirts", [](Json& j) { j["asset"]["extras"]["skirts"] = false; });
  expect_error("index",
               [](Json& j) { j["meshes"][0]["primitives"][0]["attributes"].erase("_INDEX"); });
  expect_error("depth", [](Json& j) { j["asset"]["extras"]["depth"] = 3; });
  expect_error("path", [](Json& j) { j["asset"]["extras"]["path"] = "CCXLL"; });
  expect_error("seed", [](Json& j) { j["asset"]["extras"]["seed"] = "-1"; });
  expect_error("roughness", [](Json& j) { j["asset"]["extras"]["roughness"] = 2.0; });
  expect_error("format", [](Json& j) { j["asset"]["extras"]["format_version"] = 2; });
  expect_error("step", [](Json& j) { j["asset"]["extras"]["position_step"] = 0; });
  expect_error("array", [](Json& j) { j = Json::array({j}); });
}

TEST(GlbHostile, BrokenContainerIsAnError) {
  const std::string glb = *EncodeGlb(Build(DefaultPlanet(), P("CCLLL"), 2, false));
  std::string bad = glb;
  bad[4] = 1;  // version 1
  EXPECT_FALSE(DecodeGlb(bad).ok());
  bad = glb + std::string(4, '\0');  // data beyond the length
  EXPECT_FALSE(DecodeGlb(bad).ok());
  bad = glb;
  bad[12] = static_cast<char>(bad[12] + 4);  // JSON chunk overlapping BIN
  EXPECT_FALSE(DecodeGlb(bad).ok());
  EXPECT_FALSE(DecodeGlb(WithJson(glb, Json())).ok());  // null
  EXPECT_FALSE(DecodeGlb(WithJsonText(glb, "{\"asset\": ")).ok());
  EXPECT_FALSE(DecodeGlb(WithJsonText(glb, std::string(100000, '['))).ok());
  // A deeply nested member costs no stack (nlohmann parses and frees iteratively).
  std::string text = ChunkJson(glb).dump();
  text.insert(text.size() - 1, ",\"x\":" + std::string(200000, '[') + std::string(200000, ']'));
  const std::string nested = WithJsonText(glb, text);
  EXPECT_TRUE(DecodeGlb(nested).ok());  // an unknown extra member is fine, however deep
}

// Truncations at every length and random corruptions: an error or a sound decode, no crash.
void ExpectSoundOrError(const std::string& bytes) {
  auto d = DecodeGlb(bytes);
  if (!d.ok()) return;
  ASSERT_EQ(d->normals.size(), d->positions.size());
  ASSERT_EQ(d->heights.size(), d->positions.size());
  for (const Triangle& t : d->triangles) {
    for (uint32_t i : t) ASSERT_LT(i, d->positions.size());
  }
}

TEST(GlbHostile, TruncatedAndCorruptedBytes) {
  for (bool skirts : {false, true}) {
    const std::string glb = *EncodeGlb(Build(DefaultPlanet(), P("CCLLL"), 3, skirts));
    for (size_t n = 0; n < glb.size(); ++n) {
      EXPECT_FALSE(DecodeGlb(glb.substr(0, n)).ok()) << "prefix " << n;
    }
    std::mt19937_64 rng(skirts ? 2 : 1);
    const size_t bin = 20 + U32(glb, 12);
    for (int trial = 0; trial < 3000; ++trial) {
      std::string bad = glb;
      const int flips = 1 + static_cast<int>(rng() % 4);
      for (int f = 0; f < flips; ++f) {
        // Mostly the Draco bytes; a third of the time anywhere.
        const size_t at = trial % 3 == 0 ? rng() % bad.size() : bin + rng() % (bad.size() - bin);
        bad[at] = static_cast<char>(rng());
      }
      ExpectSoundOrError(bad);
    }
  }
}

// --- Golden vectors (tests/data/glb/README.md). ---

const std::string kGoldenDir = std::string(PLANET_TEST_DATA_DIR) + "/glb/";

TEST(GlbGolden, FrozenFilesDecodeAsFrozen) {
  ExpectGoldenFilesDecodeAsFrozen(kGoldenDir, "glb", EncodeGlb, DecodeGlb);
}

TEST(GlbGolden, TruncatedOrCorruptedGoldenFilesAreErrors) {
  for (const GoldenTile& g : kGolden) {
    SCOPED_TRACE(g.name);
    const std::string glb = ReadFile(kGoldenDir + g.name + ".glb");
    ASSERT_FALSE(glb.empty());
    for (size_t n = 0; n < glb.size(); n += 1 + n / 64) {
      EXPECT_FALSE(DecodeGlb(glb.substr(0, n)).ok()) << "prefix " << n;
    }
    std::mt19937_64 rng(std::hash<std::string>()(g.name));
    for (int trial = 0; trial < 500; ++trial) {
      std::string bad = glb;
      bad[rng() % bad.size()] ^= static_cast<char>(1 + rng() % 255);
      ExpectSoundOrError(bad);
    }
  }
}

}  // namespace
}  // namespace planet::proto
