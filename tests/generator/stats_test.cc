// SeaLevel and ComputePlanetStats checked against independent recomputations: the water fraction
// by area, the height range, and the geodesic subdivision measured through the generator itself.
#include "planet/generator/stats.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "planet/generator/planet.h"
#include "planet/generator/subtree.h"

namespace planet::generator {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Planet DefaultPlanet() { return *Planet::Create(PlanetParams{}); }

// Flat triangle area in long double, so that the test's sums round differently from the library's.
long double Area(const Vertex& a, const Vertex& b, const Vertex& c) {
  const long double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
  const long double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
  const long double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
  return std::sqrt(nx * nx + ny * ny + nz * nz) / 2;
}

// Each vertex's share: a third of each of its triangles.
std::vector<long double> VertexShares(const Subtree& mesh) {
  std::vector<long double> share(mesh.vertices.size(), 0.0L);
  for (const Triangle& t : mesh.triangles) {
    const long double area = Area(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
    for (uint32_t v : t) share[v] += area / 3;
  }
  return share;
}

// The defining property of the sea level h for a fraction f: area(height < h) < f * total <=
// area(height <= h), and h is one of the vertices' heights.
void ExpectWaterFraction(const Subtree& mesh, double fraction, double sea) {
  const std::vector<long double> share = VertexShares(mesh);
  long double total = 0, below = 0, through = 0;
  bool is_a_height = false;
  for (size_t i = 0; i < share.size(); ++i) {
    const double h = mesh.vertices[i].height;
    total += share[i];
    if (h < sea) below += share[i];
    if (h <= sea) through += share[i];
    is_a_height |= h == sea;
  }
  const long double target = fraction * total;
  // One vertex holds about 1 / vertices of the area, far above this rounding allowance.
  const long double slack = 1e-9L * total;
  EXPECT_TRUE(is_a_height) << "fraction " << fraction;
  EXPECT_LT(below, target + slack) << "fraction " << fraction;
  EXPECT_GE(through, target - slack) << "fraction " << fraction;
}

// A square in two triangles of area 1/2: vertices 0 and 2 hold 1/3 each, 1 and 3 hold 1/6.
Subtree HandMesh() {
  Subtree mesh;
  mesh.vertices = {{0, 0, 0, 0.4, 0}, {1, 0, 0, 0.1, 0}, {1, 1, 0, 0.3, 0}, {0, 1, 0, 0.2, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

TEST(SeaLevel, MatchesAHandComputedMesh) {
  // Ascending: 0.1 (cumulative 1/6), 0.2 (1/3), 0.3 (2/3), 0.4 (1).
  const Subtree mesh = HandMesh();
  EXPECT_EQ(SeaLevel(mesh, 0.1), 0.1);
  EXPECT_EQ(SeaLevel(mesh, 0.2), 0.2);
  EXPECT_EQ(SeaLevel(mesh, 0.34), 0.3);
  EXPECT_EQ(SeaLevel(mesh, 0.5), 0.3);
  EXPECT_EQ(SeaLevel(mesh, 0.67), 0.4);
  EXPECT_EQ(SeaLevel(mesh, 0.0), 0.1);
  EXPECT_EQ(SeaLevel(mesh, 1.0), 0.4);
}

TEST(SeaLevel, GivesTheRequestedWaterFractionByArea) {
  const Planet planet = DefaultPlanet();
  const Subtree whole = *GenerateSubtree(planet, Path(), 7);
  const Subtree node = *GenerateSubtree(planet, *Path::FromString("CCLLL"), 6);
  for (const Subtree* mesh : {&whole, &node}) {
    for (double f : {1e-4, 0.01, 0.25, 0.5, 0.71113, 0.9, 0.9999}) {
      ExpectWaterFraction(*mesh, f, SeaLevel(*mesh, f));
    }
  }
}

TEST(SeaLevel, HandlesRunsOfEqualHeights) {
  // Heights rounded to a few values, so every split meets runs of equal heights.
  Subtree mesh = *GenerateSubtree(DefaultPlanet(), Path(), 7);
  for (Vertex& v : mesh.vertices) v.height = std::round(v.height * 300) / 300;
  for (double f : {0.001, 0.2, 0.5, 0.71113, 0.95}) ExpectWaterFraction(mesh, f, SeaLevel(mesh, f));
  for (Vertex& v : mesh.vertices) v.height = 0.25;
  EXPECT_EQ(SeaLevel(mesh, 0.5), 0.25);
}

TEST(SeaLevel, RisesWithTheWaterFraction) {
  const Subtree mesh = *GenerateSubtree(DefaultPlanet(), Path(), 6);
  double previous = -kInf;
  for (int i = 0; i <= 100; ++i) {
    const double sea = SeaLevel(mesh, i / 100.0);
    EXPECT_GE(sea, previous) << i;
    previous = sea;
  }
}

TEST(SeaLevel, EndsAreTheExtremeHeightsAndBadInputIsNaN) {
  const Subtree mesh = *GenerateSubtree(DefaultPlanet(), Path(), 5);
  double lo = kInf, hi = -kInf;
  for (const Vertex& v : mesh.vertices) {
    lo = std::min(lo, v.height);
    hi = std::max(hi, v.height);
  }
  EXPECT_EQ(SeaLevel(mesh, 0.0), lo);
  EXPECT_EQ(SeaLevel(mesh, 1.0), hi);
  EXPECT_TRUE(std::isnan(SeaLevel(mesh, kNaN)));
  EXPECT_TRUE(std::isnan(SeaLevel(Subtree{}, 0.5)));
}

TEST(PlanetStats, RejectsInvalidLevelsAndWaterFractions) {
  const Planet planet = DefaultPlanet();
  for (int level : {0, -1, kMaxSubtreeDepth + 1, INT_MAX, INT_MIN}) {
    const StatusOr<PlanetStats> stats = ComputePlanetStats(planet, level, 0.5);
    ASSERT_FALSE(stats.ok()) << level;
    EXPECT_EQ(stats.status().code(), StatusCode::kOutOfRange) << level;
  }
  for (double water : {-0.01, 1.01, kNaN, kInf, -kInf}) {
    const StatusOr<PlanetStats> stats = ComputePlanetStats(planet, 3, water);
    ASSERT_FALSE(stats.ok()) << water;
    EXPECT_EQ(stats.status().code(), StatusCode::kInvalidArgument) << water;
  }
}

TEST(PlanetStats, MeasuresTheWholePlanetMesh) {
  const Planet planet = *Planet::Create({42, 0.7, 0.2});
  const int level = 7;
  const PlanetStats stats = *ComputePlanetStats(planet, level, 0.6);
  const Subtree mesh = *GenerateSubtree(planet, Path(), level);
  EXPECT_EQ(stats.level, level);
  EXPECT_EQ(stats.vertices, SubtreeVertexCount(Path(), level));
  EXPECT_EQ(stats.triangles, SubtreeTriangleCount(level));
  EXPECT_EQ(stats.water_fraction, 0.6);
  double lo = kInf, hi = -kInf;
  for (const Vertex& v : mesh.vertices) {
    lo = std::min(lo, v.height);
    hi = std::max(hi, v.height);
  }
  EXPECT_EQ(stats.min_height, lo);
  EXPECT_EQ(stats.max_height, hi);
  EXPECT_LT(stats.min_height, stats.sea_level);
  EXPECT_LT(stats.sea_level, stats.max_height);
  ExpectWaterFraction(mesh, 0.6, stats.sea_level);
  // The area ratio, recomputed from the triangles.
  long double smallest = kInf, largest = 0;
  for (const Triangle& t : mesh.triangles) {
    const long double area = Area(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
    smallest = std::min(smallest, area);
    largest = std::max(largest, area);
  }
  EXPECT_NEAR(stats.area_ratio, static_cast<double>(largest / smallest), 1e-9);
}

TEST(PlanetStats, WaterZeroAndOneGiveTheLowestAndHighestHeights) {
  const Planet planet = DefaultPlanet();
  const PlanetStats dry = *ComputePlanetStats(planet, 6, 0.0);
  const PlanetStats flooded = *ComputePlanetStats(planet, 6, 1.0);
  EXPECT_EQ(dry.sea_level, dry.min_height);
  EXPECT_EQ(flooded.sea_level, flooded.max_height);
  EXPECT_LT(dry.min_height, dry.max_height);
}

// The plain geodesic subdivision of the tetrahedron is far from uniform: the triangles at the
// tetrahedron's corners shrink most under normalisation. Largest / smallest area by level:
//   1: 1 (the faces), 2: 2.0842, 3: 4.2544, 4: 5.7919, 6: 6.5196, 8: 6.5710, 10: 6.5742,
//   12: 6.5744, converging to about 6.5744.
// A planet with V = 1e-300 is that subdivision computed by the generator (1 + height rounds to 1),
// an independent check of the stats' own subdivision.
TEST(PlanetStats, GeodesicAreaRatioIsAFixedNumberAboveOne) {
  const Planet flat = *Planet::Create({0, 0.65, 1e-300});
  const Planet rough = *Planet::Create({9, 0.9, 0.8});
  double previous = 1;
  for (int level = 2; level <= 9; ++level) {
    const PlanetStats a = *ComputePlanetStats(flat, level, 0.5);
    const PlanetStats b = *ComputePlanetStats(rough, level, 0.5);
    std::printf("level %d geodesic area ratio %.6f\n", level, a.geodesic_area_ratio);
    EXPECT_NEAR(a.geodesic_area_ratio, a.area_ratio, 1e-9 * a.area_ratio) << level;
    EXPECT_EQ(a.geodesic_area_ratio, b.geodesic_area_ratio) << level;  // no planet in it
    EXPECT_GT(a.geodesic_area_ratio, previous) << level;
    previous = a.geodesic_area_ratio;
  }
  EXPECT_NEAR(previous, 6.5735, 1e-3);
  EXPECT_EQ(ComputePlanetStats(flat, 1, 0.5)->geodesic_area_ratio, 1.0);
}

// The paper's Fig. 9: 11 levels of subdivision (leaves at level 12, 16.8 M triangles), R 0.65,
// V 0.1, 71.113% water. Displacement adds a little non-uniformity to the geodesic mesh's.
TEST(PlanetStats, Figure9Planet) {
  const auto start = std::chrono::steady_clock::now();
  const PlanetStats stats = *ComputePlanetStats(DefaultPlanet(), 12, 0.71113);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "Fig. 9 planet: %zu vertices, %zu triangles, heights [%.6f, %.6f], sea level %.6f, "
      "area ratio %.4f, geodesic %.4f, %.2f s\n",
      stats.vertices, stats.triangles, stats.min_height, stats.max_height, stats.sea_level,
      stats.area_ratio, stats.geodesic_area_ratio, seconds);
  EXPECT_EQ(stats.triangles, size_t{16777216});
  EXPECT_LT(stats.min_height, stats.sea_level);
  EXPECT_LT(stats.sea_level, stats.max_height);
  EXPECT_NEAR(stats.geodesic_area_ratio, 6.5744, 1e-3);
  EXPECT_GT(stats.area_ratio, stats.geodesic_area_ratio);
  EXPECT_LT(stats.area_ratio, 2 * stats.geodesic_area_ratio);
}

}  // namespace
}  // namespace planet::generator
