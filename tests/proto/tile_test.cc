#include "planet/proto/tile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "planet/generator/subtree.h"
#include "planet/proto/formats.h"
#include "planet/proto/quantization.h"

namespace planet::proto {
namespace {

using generator::Vertex;

PlanetInfo Info(uint64_t seed = 0, double roughness = 0.65, double variance = 0.1) {
  auto info = MakePlanetInfo({seed, roughness, variance}, kDefaultWaterFraction);
  EXPECT_TRUE(info.ok()) << info.status().ToString();
  return *info;
}

Tile Build(const PlanetInfo& info, const char* path, int depth, bool skirts) {
  auto tile = BuildTile(info, *Path::FromString(path), depth, skirts);
  EXPECT_TRUE(tile.ok()) << tile.status().ToString();
  return std::move(tile).value();
}

double Distance(const Vertex& v, const std::array<double, 3>& c) {
  return std::sqrt((v.x - c[0]) * (v.x - c[0]) + (v.y - c[1]) * (v.y - c[1]) +
                   (v.z - c[2]) * (v.z - c[2]));
}

TEST(PlanetInfo, SeaLevelLiesBetweenTheHeightExtremes) {
  const PlanetInfo info = Info();
  EXPECT_LT(info.min_height, info.sea_level);
  EXPECT_LT(info.sea_level, info.max_height);
  EXPECT_EQ(info.water_fraction, kDefaultWaterFraction);
}

TEST(PlanetInfo, RejectsBadWaterFractionsAndParameters) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double water : {-0.01, 1.01, nan}) {
    auto info = MakePlanetInfo({}, water);
    ASSERT_FALSE(info.ok());
    EXPECT_NE(info.status().message().find("water"), std::string::npos);
  }
  EXPECT_FALSE(MakePlanetInfo({0, 0.0, 0.1}, 0.5).ok());
  EXPECT_FALSE(MakePlanetInfo({0, 0.65, 1.5}, 0.5).ok());
}

TEST(Tile, FactsDescribeTheTile) {
  const PlanetInfo info = Info(3);
  const Tile tile = Build(info, "CCLLL", 4, false);
  const TileFacts& f = tile.facts;
  EXPECT_EQ(f.path.ToString(), "CCLLL");
  EXPECT_EQ(f.depth, 4);
  EXPECT_FALSE(f.skirts);
  EXPECT_EQ(f.position_step, PositionStep(9));
  EXPECT_EQ(tile.vertices.size(), generator::SubtreeVertexCount(f.path, 4));
  EXPECT_EQ(tile.normals.size(), tile.vertices.size());
  EXPECT_EQ(tile.skirt_vertex_begin, tile.vertices.size());
  EXPECT_EQ(tile.skirt_triangle_begin, tile.triangles.size());
  double lo = tile.vertices[0].height, hi = lo;
  for (const Vertex& v : tile.vertices) {
    lo = std::min(lo, v.height);
    hi = std::max(hi, v.height);
    EXPECT_LE(Distance(v, f.center), f.radius);
  }
  EXPECT_EQ(f.min_height, lo);
  EXPECT_EQ(f.max_height, hi);
}

TEST(Tile, SkirtsHangEveryBorderVertexByTheGeometricErrorFacingOutward) {
  const PlanetInfo info = Info();
  const int depth = 3;
  const uint32_t n = 1u << depth;
  const Tile plain = Build(info, "TRC", depth, false);
  const Tile tile = Build(info, "TRC", depth, true);
  ASSERT_TRUE(tile.facts.skirts);
  EXPECT_EQ(tile.skirt_vertex_begin, plain.vertices.size());
  EXPECT_EQ(tile.vertices.size(), plain.vertices.size() + 3 * n);
  EXPECT_EQ(tile.triangles.size(), plain.triangles.size() + 6 * n);
  const double drop = tile.facts.geometric_error;
  for (uint32_t i = tile.skirt_vertex_begin; i < tile.vertices.size(); ++i) {
    EXPECT_LE(Distance(tile.vertices[i], tile.facts.center), tile.facts.radius);
  }
  // Each skirt triangle has one or two skirt vertices, each exactly `drop` below a border vertex
  // along the same ray, and its normal points away from the tile's centre.
  for (uint32_t t = tile.skirt_triangle_begin; t < tile.triangles.size(); ++t) {
    const auto& tri = tile.triangles[t];
    const Vertex &a = tile.vertices[tri[0]], &b = tile.vertices[tri[1]], &c = tile.vertices[tri[2]];
    const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
    const double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
    const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    const double mx = (a.x + b.x + c.x) / 3 - tile.facts.center[0];
    const double my = (a.y + b.y + c.y) / 3 - tile.facts.center[1];
    const double mz = (a.z + b.z + c.z) / 3 - tile.facts.center[2];
    EXPECT_GT(nx * mx + ny * my + nz * mz, 0) << "skirt triangle " << t;
  }
  for (uint32_t i = 0; i < 3 * n; ++i) {
    const Vertex& low = tile.vertices[tile.skirt_vertex_begin + i];
    bool found = false;
    for (uint32_t v = 0; v < plain.vertices.size() && !found; ++v) {
      const Vertex& high = plain.vertices[v];
      if (std::abs(high.height - drop - low.height) > 1e-15) continue;
      const double r = 1 + high.height, r_low = 1 + low.height;
      found = std::abs(high.x / r - low.x / r_low) < 1e-14 &&
              std::abs(high.y / r - low.y / r_low) < 1e-14 &&
              std::abs(high.z / r - low.z / r_low) < 1e-14;
    }
    EXPECT_TRUE(found) << "skirt vertex " << i;
  }
}

TEST(Tile, TheWholePlanetHasNoSkirts) {
  const Tile tile = Build(Info(), "", 2, true);
  EXPECT_FALSE(tile.facts.skirts);
  EXPECT_EQ(tile.skirt_vertex_begin, tile.vertices.size());
}

TEST(Tile, GeometricErrorBoundsTheSurfaceBelowEachLeaf) {
  // Every vertex of a much deeper subtree lies within the leaf error of its leaf's flat triangle,
  // measured radially (the bound's own sense).
  for (double roughness : {0.5, 0.65, 0.9}) {
    const PlanetInfo info = Info(11, roughness, 0.3);
    const generator::Planet planet = *generator::Planet::Create(info.params);
    for (const char* text : {"C", "LTR", "CCLLLTRC"}) {
      const Path leaf = *Path::FromString(text);
      const double error = LeafGeometricError(planet, leaf.level());
      const auto corners = generator::ComputeNodeCorners(planet, leaf);
      const auto deep = *generator::GenerateSubtree(planet, leaf, 6);
      // The flat triangle's plane through the three corners.
      const auto& A = corners.vertex[0];
      const auto& B = corners.vertex[1];
      const auto& C = corners.vertex[2];
      const double ux = B.x - A.x, uy = B.y - A.y, uz = B.z - A.z;
      const double vx = C.x - A.x, vy = C.y - A.y, vz = C.z - A.z;
      double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
      const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
      nx /= len, ny /= len, nz /= len;
      for (const Vertex& v : deep.vertices) {
        const double off_plane = (v.x - A.x) * nx + (v.y - A.y) * ny + (v.z - A.z) * nz;
        EXPECT_LE(std::abs(off_plane), error) << text << " R " << roughness;
      }
    }
  }
}

TEST(Tile, RejectsInvalidSubtrees) {
  const PlanetInfo info = Info();
  EXPECT_FALSE(BuildTile(info, Path(), 0, false).ok());
  EXPECT_FALSE(BuildTile(info, *Path::FromString("CC"), -1, false).ok());
  EXPECT_FALSE(BuildTile(info, *Path::FromString(std::string(29, 'C')), 2, false).ok());
  PlanetInfo bad = info;
  bad.params.roughness = 2;
  EXPECT_FALSE(BuildTile(bad, *Path::FromString("CC"), 1, false).ok());
}

TEST(Format, NamesRoundTripAndUnknownNamesAreErrors) {
  for (Format f : {Format::kGlb, Format::kDrc, Format::kFpt}) {
    EXPECT_EQ(*ParseFormat(FormatName(f)), f);
    EXPECT_FALSE(FormatMediaType(f).empty());
  }
  EXPECT_FALSE(ParseFormat("png").ok());
  EXPECT_FALSE(ParseFormat("").ok());
  EXPECT_FALSE(ParseFormat("GLB").ok());
}

TEST(Format, DecodeRejectsBytesOfNoKnownFormat) {
  EXPECT_FALSE(Decode("").ok());
  EXPECT_FALSE(Decode("GIF89a").ok());
  EXPECT_FALSE(Decode(std::string(100, '\0')).ok());
}

TEST(Quantization, StepIsAPowerOfTwoBelowOnePercentOfTheSmallestEdge) {
  for (int level = 1; level <= 30; ++level) {
    const double step = PositionStep(level);
    int exponent;
    EXPECT_EQ(std::frexp(step, &exponent), 0.5);
    // The geodesic subdivision's shortest edge at a level is above 1.2 * 2^-level.
    EXPECT_LT(std::sqrt(3.0) / 2 * step, 0.01 * 1.2 * std::ldexp(1.0, -level));
  }
  EXPECT_EQ(QuantizationBits(1.0, 1.0), 1);
  EXPECT_EQ(QuantizationBits(1023.0, 1.0), 10);
  EXPECT_EQ(QuantizationBits(1024.0, 1.0), 11);
}

}  // namespace
}  // namespace planet::proto
