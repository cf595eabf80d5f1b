// The golden vectors the glb and drc suites share (tests/data/glb/README.md; drc has the same
// tiles): the frozen tiles, and the expectation a decoder must reproduce bit for bit, as JSON,
// with FNV-1a digests any language can recompute.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "mesh_test_utils.h"
#include "planet/proto/formats.h"

namespace planet::proto::mesh_test {

using Json = nlohmann::ordered_json;

struct GoldenTile {
  const char* name;
  uint64_t seed;
  double roughness, variance, water;
  const char* path;
  int depth;
  bool skirts;
};
inline constexpr GoldenTile kGolden[] = {
    {"cclll_d3", 0, 0.65, 0.1, kDefaultWaterFraction, "CCLLL", 3, false},
    {"level28_d2_skirts", 0, 0.65, 0.1, kDefaultWaterFraction, "CCLLLTRCLTTLRCCLTRLCTLRCLTRC", 2,
     true},
    {"root_d2", 0, 0.65, 0.1, kDefaultWaterFraction, "", 2, false},
    {"seed_d3_skirts", 12345678901234567890ull, 0.6, 0.12, 0.5, "TRL", 3, true},
};

// FNV-1a over the little-endian bytes of the values: a digest any language can recompute.
struct Fnv {
  uint64_t h = 0xcbf29ce484222325ull;
  template <typename T>
  void Add(const T& v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    for (unsigned char c : b) h = (h ^ c) * 0x100000001b3ull;
  }
  std::string Hex() const {
    char s[17];
    std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(h));
    return s;
  }
};

inline Json FactsJson(const TileFacts& f) {
  const PlanetInfo& p = f.planet;
  return Json{{"format_version", f.format_version},
              {"generation_version", f.generation_version},
              {"seed", std::to_string(p.params.seed)},
              {"roughness", p.params.roughness},
              {"variance", p.params.variance},
              {"water_fraction", p.water_fraction},
              {"sea_level", p.sea_level},
              {"planet_min_height", p.min_height},
              {"planet_max_height", p.max_height},
              {"path", f.path.ToString()},
              {"depth", f.depth},
              {"skirts", f.skirts},
              {"center", f.center},
              {"radius", f.radius},
              {"min_height", f.min_height},
              {"max_height", f.max_height},
              {"geometric_error", f.geometric_error},
              {"position_step", f.position_step}};
}

// What a decoder must reproduce, bit for bit.
inline Json Expectation(const DecodedTile& d) {
  Fnv positions, normals, heights, morph_heights, colors, triangles;
  for (size_t i = 0; i < d.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) positions.Add(d.positions[i][k]), normals.Add(d.normals[i][k]);
    heights.Add(d.heights[i]);
    morph_heights.Add(d.morph_heights[i]);
    for (uint8_t c : d.colors[i]) colors.Add(c);
  }
  for (const Triangle& t : d.triangles)
    for (uint32_t i : t) triangles.Add(i);
  return Json{{"facts", FactsJson(d.facts)},
              {"vertex_count", d.positions.size()},
              {"triangle_count", d.triangles.size()},
              {"skirt_vertex_begin", d.skirt_vertex_begin},
              {"skirt_triangle_begin", d.skirt_triangle_begin},
              {"first_vertex",
               {{"position", d.positions[0]},
                {"normal", d.normals[0]},
                {"height", d.heights[0]},
                {"morph_height", d.morph_heights[0]},
                {"color", d.colors[0]},
                {"triangle", d.triangles[0]}}},
              {"fnv1a64",
               {{"positions", positions.Hex()},
                {"normals", normals.Hex()},
                {"heights", heights.Hex()},
                {"morph_heights", morph_heights.Hex()},
                {"colors", colors.Hex()},
                {"triangles", triangles.Hex()}}}};
}

inline Tile BuildGolden(const GoldenTile& g) {
  auto info = MakePlanetInfo({g.seed, g.roughness, g.variance}, g.water);
  EXPECT_TRUE(info.ok());
  return Build(*info, P(g.path), g.depth, g.skirts);
}

// The frozen golden files of one format (DIR/NAME.EXTENSION and DIR/NAME.json) decode to their
// expectations, and today's generator still makes each tile (within the quantisation).
// PLANET_REGENERATE_GOLDEN=1 rewrites the files first: only for a new format version, never to
// make a test pass.
inline void ExpectGoldenFilesDecodeAsFrozen(
    const std::string& dir, const std::string& extension,
    const std::function<generator::StatusOr<std::string>(const Tile&)>& encode,
    const std::function<generator::StatusOr<DecodedTile>(std::string_view)>& decode) {
  if (std::getenv("PLANET_REGENERATE_GOLDEN") != nullptr) {
    for (const GoldenTile& g : kGolden) {
      const std::string bytes = *encode(BuildGolden(g));
      std::ofstream(dir + g.name + "." + extension, std::ios::binary) << bytes;
      std::ofstream(dir + g.name + ".json") << Expectation(*decode(bytes)).dump(2) << '\n';
    }
  }
  for (const GoldenTile& g : kGolden) {
    SCOPED_TRACE(g.name);
    const std::string bytes = ReadFile(dir + g.name + "." + extension);
    ASSERT_FALSE(bytes.empty()) << "missing golden file";
    auto decoded = decode(bytes);
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    const Json expected = Json::parse(ReadFile(dir + g.name + ".json"));
    EXPECT_EQ(Expectation(*decoded), expected);
    if (decoded->facts.generation_version == kGenerationVersion) {
      ExpectRoundTrip(BuildGolden(g), *decoded);
    }
  }
}

}  // namespace planet::proto::mesh_test
