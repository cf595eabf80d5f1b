#include "planet/generator/vertex.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "planet/generator/planet.h"

namespace planet::generator {
namespace {

TEST(Tetrahedron, VerticesAreTable2NormalisedExactly) {
  const double third = 1.0 / 3.0;
  const Vertex expected[4] = {{0, 0, 1, 0, 0},
                              {0, std::sqrt(8.0) / 3.0, -third, 0, 0},
                              {std::sqrt(6.0) / 3.0, -std::sqrt(2.0) / 3.0, -third, 0, 0},
                              {-std::sqrt(6.0) / 3.0, -std::sqrt(2.0) / 3.0, -third, 0, 0}};
  const double table2[4][3] = {{0.0, 0.0, 1.0},
                               {0.0, 0.942809, -0.333333},
                               {0.816497, -0.471405, -0.333333},
                               {-0.816497, -0.471405, -0.333333}};
  for (int i = 0; i < 4; ++i) {
    const Vertex& v = TetrahedronVertex(i);
    EXPECT_EQ(v, expected[i]) << i;
    EXPECT_NEAR(v.x, table2[i][0], 1e-6);
    EXPECT_NEAR(v.y, table2[i][1], 1e-6);
    EXPECT_NEAR(v.z, table2[i][2], 1e-6);
    EXPECT_NEAR(std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z), 1.0, 1e-15);
  }
}

TEST(Tetrahedron, IsRegular) {
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) {
      const Vertex &p = TetrahedronVertex(i), &q = TetrahedronVertex(j);
      const double d = std::hypot(p.x - q.x, p.y - q.y, p.z - q.z);
      EXPECT_NEAR(d, std::sqrt(8.0 / 3.0), 1e-15);
    }
  }
}

TEST(Planet, AcceptsTheHalfOpenUnitIntervalOnly) {
  EXPECT_TRUE(Planet::Create({0, 1.0, 1.0}).ok());
  EXPECT_TRUE(Planet::Create({0, 1e-300, 1e-300}).ok());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {0.0, -0.0, -0.5, 1.0000001, 2.0, nan, inf, -inf}) {
    auto r = Planet::Create({0, bad, 0.1});
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find("roughness"), std::string::npos);
    auto v = Planet::Create({0, 0.65, bad});
    ASSERT_FALSE(v.ok()) << bad;
    EXPECT_NE(v.status().message().find("variance"), std::string::npos);
  }
}

TEST(Planet, DisplacementRangeShrinksByRoughnessPerLevel) {
  const Planet planet = *Planet::Create({0, 0.65, 0.1});
  double expected = 0.1;
  EXPECT_EQ(planet.delta_height(0), expected);
  for (int level = 1; level <= Path::kMaxLevel; ++level) {
    expected *= 0.65;
    EXPECT_EQ(planet.delta_height(level), expected);
  }
}

TEST(Planet, FineScaleScheduleSwitchesFactorAfterTheDetailLevel) {
  for (int detail_level : {1, 9, 29, 30}) {
    const Planet planet = *Planet::Create({3, 0.65, 0.1, detail_level, 0.4});
    double expected = 0.1;
    EXPECT_EQ(planet.delta_height(0), expected);
    for (int level = 1; level <= Path::kMaxLevel; ++level) {
      expected *= level <= detail_level ? 0.65 : 0.4;
      EXPECT_EQ(planet.delta_height(level), expected) << detail_level << " " << level;
    }
  }
}

TEST(Planet, ScheduleOffIsThePapersPlanet) {
  const Planet paper = *Planet::Create({3, 0.65, 0.1});
  const Planet off = *Planet::Create({3, 0.65, 0.1, 0, kDefaultDetailRoughness});
  for (int level = 0; level <= Path::kMaxLevel; ++level) {
    EXPECT_EQ(off.delta_height(level), paper.delta_height(level));
  }
  // Detail level 30 changes no range a vertex uses (the last subdivision is of level 29 nodes).
  const Planet at30 = *Planet::Create({3, 0.65, 0.1, 30, 0.1});
  for (int level = 0; level <= Path::kMaxLevel; ++level) {
    EXPECT_EQ(at30.delta_height(level), paper.delta_height(level));
  }
}

TEST(Planet, RejectsBadDetailParameters) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int bad : {-1, 31, 1000}) {
    auto r = Planet::Create({0, 0.65, 0.1, bad, 0.4});
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_EQ(r.status().code(), StatusCode::kOutOfRange);
    EXPECT_NE(r.status().message().find("detail_level"), std::string::npos);
  }
  for (double bad : {0.0, -0.4, 1.5, nan}) {
    auto r = Planet::Create({0, 0.65, 0.1, 9, bad});
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find("detail_roughness"), std::string::npos);
  }
  // One planet, one key: R_f means nothing with the schedule off, so it must be the default.
  auto off = Planet::Create({0, 0.65, 0.1, 0, 0.3});
  ASSERT_FALSE(off.ok());
  EXPECT_NE(off.status().message().find("detail_level"), std::string::npos);
  EXPECT_TRUE(Planet::Create({0, 0.65, 0.1, 9, 1.0}).ok());
}

TEST(VertexHash, UnitIntervalCoversZeroToJustBelowOne) {
  EXPECT_EQ(UnitInterval(0), 0.0);
  EXPECT_EQ(UnitInterval(~uint64_t{0}), 1.0 - 0x1.0p-53);
  EXPECT_EQ(UnitInterval(uint64_t{1} << 63), 0.5);
}

TEST(VertexHash, IsUniformEnoughForTerrain) {
  // 10^5 keys along an edge: the mean and the spread of u match a uniform distribution.
  const Planet planet = *Planet::Create({7, 0.65, 0.1});
  LatticePoint key;
  double sum = 0, sum_sq = 0;
  const int count = 100000;
  for (int i = 0; i < count; ++i) {
    key.w = {static_cast<uint32_t>(i) * 4, kLatticeOne - static_cast<uint32_t>(i) * 4, 0, 0};
    const double u = UnitInterval(VertexHash(planet.seed_key(), key));
    sum += u;
    sum_sq += u * u;
  }
  const double mean = sum / count, variance = sum_sq / count - mean * mean;
  EXPECT_NEAR(mean, 0.5, 0.005);
  EXPECT_NEAR(variance, 1.0 / 12.0, 0.002);
}

TEST(VertexHash, DependsOnTheSeed) {
  LatticePoint key;
  key.w = {kLatticeOne / 2, 0, kLatticeOne / 2, 0};
  const Planet a = *Planet::Create({1, 0.65, 0.1});
  const Planet b = *Planet::Create({2, 0.65, 0.1});
  EXPECT_NE(VertexHash(a.seed_key(), key), VertexHash(b.seed_key(), key));
}

TEST(LatticeMidpoint, HalvesEachWeight) {
  const LatticePoint m = LatticeMidpoint(TetrahedronLatticePoint(0), TetrahedronLatticePoint(3));
  EXPECT_EQ(m.w, (std::array<uint32_t, 4>{kLatticeOne / 2, 0, 0, kLatticeOne / 2}));
}

TEST(DisplacedMidpoint, IsSymmetricInItsEndpointsBitForBit) {
  const Planet planet = *Planet::Create({3, 0.9, 0.8});
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> coord(-1, 1), height(-0.3, 0.3);
  LatticePoint key;
  key.w = {kLatticeOne / 4, kLatticeOne / 4, kLatticeOne / 2, 0};
  for (int i = 0; i < 1000; ++i) {
    const Vertex p{coord(rng), coord(rng), coord(rng) + 2, height(rng), 0};
    const Vertex q{coord(rng), coord(rng), coord(rng) + 2, height(rng), 0};
    EXPECT_EQ(DisplacedMidpoint(planet, 3, p, q, key), DisplacedMidpoint(planet, 3, q, p, key));
  }
}

TEST(DisplacedMidpoint, LiesAlongTheEdgeSumAtTheMeanHeightPlusHalfTheRange) {
  const Planet planet = *Planet::Create({4, 0.65, 0.5});
  const Vertex& p = TetrahedronVertex(0);
  const Vertex& q = TetrahedronVertex(1);
  for (int level = 1; level < Path::kMaxLevel; ++level) {
    LatticePoint key = LatticeMidpoint(TetrahedronLatticePoint(0), TetrahedronLatticePoint(1));
    key.w[2] += static_cast<uint32_t>(level);  // any key: only the range is checked
    key.w[0] -= static_cast<uint32_t>(level);
    const Vertex m = DisplacedMidpoint(planet, level, p, q, key);
    EXPECT_EQ(m.morph_height, 0.0);
    EXPECT_LT(std::abs(m.height), planet.delta_height(level) / 2 + 1e-17);
    const double sx = p.x + q.x, sy = p.y + q.y, sz = p.z + q.z;
    const double len = std::sqrt(sx * sx + sy * sy + sz * sz);
    EXPECT_NEAR(m.x, sx / len * (1 + m.height), 1e-15);
    EXPECT_NEAR(m.y, sy / len * (1 + m.height), 1e-15);
    EXPECT_NEAR(m.z, sz / len * (1 + m.height), 1e-15);
  }
}

TEST(NodeCorners, OfTheRootChildrenAreTable1) {
  const Planet planet = *Planet::Create({});
  const int faces[4][3] = {{2, 1, 0}, {0, 3, 2}, {1, 2, 3}, {3, 0, 1}};
  for (int f = 0; f < 4; ++f) {
    const NodeCorners c = ComputeNodeCorners(planet, Path().child(static_cast<Child>(f)));
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(c.vertex[i], TetrahedronVertex(faces[f][i]));
      EXPECT_EQ(c.key[i], TetrahedronLatticePoint(faces[f][i]));
    }
  }
  const NodeCorners root = ComputeNodeCorners(planet, Path());
  for (int i = 0; i < 3; ++i) EXPECT_EQ(root.vertex[i], TetrahedronVertex(0));
}

TEST(NodeCorners, TetrahedronVerticesStayOnTheUnitSphereAtEveryLevel) {
  // The T child keeps corner a, so "TTTT..." keeps tetrahedron vertex a undisplaced.
  const Planet planet = *Planet::Create({5, 1.0, 1.0});
  const NodeCorners c = ComputeNodeCorners(planet, *Path::FromString(std::string(30, 'T')));
  EXPECT_EQ(c.vertex[0], TetrahedronVertex(0));
}

}  // namespace
}  // namespace planet::generator
