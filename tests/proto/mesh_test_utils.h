// What the glb and drc suites share (as Draco's draco_test_utils.h): planets and tiles to test
// with, geometry helpers, and the round-trip check against the documented quantisation. Both
// formats carry the same Draco mesh, so one check serves both (proto/spec/glb.md, drc.md).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "planet/proto/formats.h"
#include "planet/proto/palette.h"

namespace planet::proto::mesh_test {

using Vec3 = std::array<double, 3>;

inline PlanetInfo Info(uint64_t seed = 0, double roughness = 0.65, double variance = 0.1) {
  auto info = MakePlanetInfo({seed, roughness, variance}, kDefaultWaterFraction);
  EXPECT_TRUE(info.ok()) << info.status().ToString();
  return *info;
}

inline const PlanetInfo& DefaultPlanet() {
  static const PlanetInfo info = Info();
  return info;
}

inline Tile Build(const PlanetInfo& info, Path path, int depth, bool skirts) {
  auto tile = BuildTile(info, path, depth, skirts);
  EXPECT_TRUE(tile.ok()) << tile.status().ToString();
  return std::move(tile).value();
}

inline Path P(const char* text) { return *Path::FromString(text); }

inline Vec3 Pos(const generator::Vertex& v) { return {v.x, v.y, v.z}; }

inline double Dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

inline double SmallestEdge(const Tile& tile) {
  double smallest = INFINITY;
  for (uint32_t t = 0; t < tile.skirt_triangle_begin; ++t) {
    for (int k = 0; k < 3; ++k) {
      smallest = std::min(smallest, Dist(Pos(tile.vertices[tile.triangles[t][k]]),
                                         Pos(tile.vertices[tile.triangles[t][(k + 1) % 3]])));
    }
  }
  return smallest;
}

// COLOR_0 is linear (glTF): palette.h's sRGB through the sRGB transfer function, in bytes.
inline std::array<uint8_t, 4> LinearColour(const Rgb& c) {
  const auto linear = [](double v) {
    return ToByte(v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4));
  };
  return {linear(c.r), linear(c.g), linear(c.b), 255};
}

// A triangle up to rotation (winding kept).
inline Triangle Canonical(Triangle t) {
  std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  return t;
}

// Checks a decode against the tile within the documented quantisation (glb.md, drc.md):
// positions and heights on the grid of the position step (so within sqrt(3)/2 and 1/2 steps),
// normals within 0.1 degrees, exact colours, the same triangles and skirt partition.
inline void ExpectRoundTrip(const Tile& tile, const DecodedTile& d) {
  const double step = tile.facts.position_step;
  ASSERT_EQ(d.positions.size(), tile.vertices.size());
  ASSERT_EQ(d.triangles.size(), tile.triangles.size());
  EXPECT_EQ(d.skirt_vertex_begin, tile.skirt_vertex_begin);
  EXPECT_EQ(d.skirt_triangle_begin, tile.skirt_triangle_begin);
  const Elevation e{tile.facts.planet.min_height, tile.facts.planet.sea_level,
                    tile.facts.planet.max_height};
  double worst = 0, worst_height = 0, worst_cos = 1;
  // Vertices come back in the canonical order.
  for (size_t i = 0; i < d.positions.size(); ++i) {
    const generator::Vertex& v = tile.vertices[i];
    worst = std::max(worst, Dist(Pos(v), d.positions[i]));
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(d.positions[i][k], std::round(Pos(v)[k] / step) * step) << "off the grid";
    }
    ASSERT_EQ(d.heights[i], std::round(v.height / step) * step) << "off the grid";
    ASSERT_EQ(d.morph_heights[i], std::round(v.morph_height / step) * step) << "off the grid";
    worst_height = std::max({worst_height, std::abs(d.heights[i] - v.height),
                             std::abs(d.morph_heights[i] - v.morph_height)});
    const auto& n = tile.normals[i];
    worst_cos = std::min(worst_cos,
                         n[0] * d.normals[i][0] + n[1] * d.normals[i][1] + n[2] * d.normals[i][2]);
    const bool skirt = i >= tile.skirt_vertex_begin;
    const Rgb c = ElevationColour(skirt ? v.height + tile.facts.geometric_error : v.height, e);
    EXPECT_EQ(d.colors[i], LinearColour(c));
  }
  EXPECT_LE(worst, std::sqrt(3.0) / 2 * step) << "position error in steps: " << worst / step;
  EXPECT_LE(worst_height, 0.5 * step) << "height error in steps: " << worst_height / step;
  EXPECT_GE(worst_cos, std::cos(0.1 * M_PI / 180));
  // Triangles in Draco's order: the same set, the same winding, skirts last.
  std::multiset<Triangle> original, decoded;
  for (const Triangle& t : tile.triangles) original.insert(Canonical(t));
  for (size_t i = 0; i < d.triangles.size(); ++i) {
    const Triangle& t = d.triangles[i];
    decoded.insert(Canonical(t));
    const bool skirt = t[0] >= tile.skirt_vertex_begin || t[1] >= tile.skirt_vertex_begin ||
                       t[2] >= tile.skirt_vertex_begin;
    EXPECT_EQ(skirt, i >= d.skirt_triangle_begin);
  }
  EXPECT_TRUE(original == decoded) << "triangles differ (or their winding)";
}

// Encodes with `encode`, decodes with `decode` (EncodeGlb/DecodeGlb, EncodeDrc/DecodeDrc); an
// empty tile (and a test failure) if either fails.
template <typename Encode, typename Decode>
DecodedTile RoundTripWith(const Tile& tile, Encode encode, Decode decode) {
  auto bytes = encode(tile);
  EXPECT_TRUE(bytes.ok()) << bytes.status().ToString();
  if (!bytes.ok()) return {};
  auto decoded = decode(*bytes);
  EXPECT_TRUE(decoded.ok()) << decoded.status().ToString();
  return decoded.ok() ? std::move(decoded).value() : DecodedTile{};
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

using RoundTripFn = std::function<DecodedTile(const Tile&)>;

// Level 1 (the root's faces), 15 and 30 (the deepest leaves): every decoded vertex within 1 % of
// the tile's smallest edge of the generated one.
inline void ExpectVertexErrorBelowOnePercentOfTheSmallestEdge(const RoundTripFn& round_trip) {
  const std::string deep = "CCLLLTRCLTTLRCCLTRLCTLRCLTRC";  // level 28
  const struct {
    Path path;
    int depth;
  } cases[] = {{Path(), 1},
               {P("C"), 0},
               {P("L"), 4},
               {P("CCLLLTRCLTTLRC"), 1},
               {P("TRLCTLRCLTRCCL"), 4},
               {P(deep.c_str()), 2},
               {P((deep + "LT").c_str()), 0}};
  for (const auto& c : cases) {
    for (bool skirts : {false, true}) {
      SCOPED_TRACE(c.path.ToString() + " depth " + std::to_string(c.depth) +
                   (skirts ? " skirts" : ""));
      const Tile tile = Build(DefaultPlanet(), c.path, c.depth, skirts);
      const DecodedTile d = round_trip(tile);
      ASSERT_EQ(d.positions.size(), tile.vertices.size());
      double worst = 0;
      for (size_t i = 0; i < d.positions.size(); ++i) {
        worst = std::max(worst, Dist(Pos(tile.vertices[i]), d.positions[i]));
      }
      const double edge = SmallestEdge(tile);
      EXPECT_LT(worst, 0.01 * edge) << c.path.ToString() << " depth " << c.depth;
      ::testing::Test::RecordProperty(
          "level_" + std::to_string(c.path.level() + c.depth) + "_error_percent",
          std::to_string(100 * worst / edge));
    }
  }
}

// A node and its three edge neighbours: every vertex two of them share decodes to one normal
// (and one position and height).
inline void ExpectSharedBorderVerticesDecodeToIdenticalNormals(const RoundTripFn& round_trip) {
  for (const char* centre : {"CCLLL", "TRLCTLRCLTRCCLTRL"}) {
    const Path p = P(centre);
    const Path ring[] = {p, p.left(), p.right(), p.bottom()};
    std::vector<Tile> tiles;
    std::vector<DecodedTile> decoded;
    for (const Path& q : ring) {
      tiles.push_back(Build(DefaultPlanet(), q, 3, false));
      decoded.push_back(round_trip(tiles.back()));
      ASSERT_EQ(decoded.back().positions.size(), tiles.back().vertices.size());
    }
    for (size_t a = 0; a < 4; ++a) {
      for (size_t b = a + 1; b < 4; ++b) {
        // Shared vertices: bit-identical generated positions.
        std::map<Vec3, size_t> in_b;
        for (size_t j = 0; j < decoded[b].positions.size(); ++j) {
          in_b[Pos(tiles[b].vertices[j])] = j;
        }
        int shared = 0, inputs_differ = 0;
        for (size_t i = 0; i < decoded[a].positions.size(); ++i) {
          const auto it = in_b.find(Pos(tiles[a].vertices[i]));
          if (it == in_b.end()) continue;
          ++shared;
          if (tiles[a].normals[i] != tiles[b].normals[it->second]) {
            ++inputs_differ;
          }
          const size_t j = it->second;
          EXPECT_EQ(decoded[a].normals[i], decoded[b].normals[j])
              << ring[a].ToString() << " / " << ring[b].ToString();
          // And the same position and heights, bit for bit: no crack, no geomorph gap.
          EXPECT_EQ(decoded[a].positions[i], decoded[b].positions[j]);
          EXPECT_EQ(decoded[a].heights[i], decoded[b].heights[j]);
          EXPECT_EQ(decoded[a].morph_heights[i], decoded[b].morph_heights[j]);
        }
        // The centre shares an edge (2^3 + 1 vertices) with each neighbour.
        if (a == 0) {
          EXPECT_EQ(shared, 9) << ring[b].ToString();
        }
        EXPECT_EQ(inputs_differ, 0) << "BuildTile's normals differ across " << ring[a].ToString()
                                    << " / " << ring[b].ToString();
      }
    }
  }
}

// Every fact but the format version (the encoder's own) comes back exactly.
inline void ExpectFactsEqual(const TileFacts& a, const TileFacts& b) {
  EXPECT_EQ(b.generation_version, a.generation_version);
  EXPECT_EQ(b.planet.params.seed, a.planet.params.seed);
  EXPECT_EQ(b.planet.params.roughness, a.planet.params.roughness);
  EXPECT_EQ(b.planet.params.variance, a.planet.params.variance);
  EXPECT_EQ(b.planet.water_fraction, a.planet.water_fraction);
  EXPECT_EQ(b.planet.sea_level, a.planet.sea_level);
  EXPECT_EQ(b.planet.min_height, a.planet.min_height);
  EXPECT_EQ(b.planet.max_height, a.planet.max_height);
  EXPECT_EQ(b.path, a.path);
  EXPECT_EQ(b.depth, a.depth);
  EXPECT_EQ(b.skirts, a.skirts);
  EXPECT_EQ(b.center, a.center);
  EXPECT_EQ(b.radius, a.radius);
  EXPECT_EQ(b.min_height, a.min_height);
  EXPECT_EQ(b.max_height, a.max_height);
  EXPECT_EQ(b.geometric_error, a.geometric_error);
  EXPECT_EQ(b.position_step, a.position_step);
}

}  // namespace planet::proto::mesh_test
