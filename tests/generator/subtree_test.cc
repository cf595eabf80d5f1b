// Properties of direct subtree generation: a subtree generated alone is bit-identical to the same
// region of any larger subtree and of the whole planet, and neighbouring tiles share their edges.
#include "planet/generator/subtree.h"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace planet::generator {
namespace {

Planet MakePlanet(uint64_t seed = 0, double roughness = 0.65, double variance = 0.1) {
  return *Planet::Create(PlanetParams{seed, roughness, variance});
}

Path RandomPath(std::mt19937_64& rng, int level) {
  Path p;
  for (int i = 0; i < level; ++i) p = p.child(static_cast<Child>(rng() % 4));
  return p;
}

Subtree Generate(const Planet& planet, Path path, int depth) {
  auto subtree = GenerateSubtree(planet, path, depth);
  EXPECT_TRUE(subtree.ok()) << subtree.status().ToString();
  return std::move(subtree).value();
}

// The corner vertices of triangle i, by value.
std::array<Vertex, 3> Corners(const Subtree& s, size_t i) {
  return {s.vertices[s.triangles[i][0]], s.vertices[s.triangles[i][1]],
          s.vertices[s.triangles[i][2]]};
}

TEST(Subtree, HasTheDocumentedCounts) {
  const Planet planet = MakePlanet();
  for (int depth = 0; depth <= 6; ++depth) {
    const Subtree s = Generate(planet, *Path::FromString("CT"), depth);
    const size_t n = size_t{1} << depth;
    EXPECT_EQ(s.vertices.size(), (n + 1) * (n + 2) / 2);
    EXPECT_EQ(s.triangles.size(), n * n);
    EXPECT_EQ(s.vertices.size(), SubtreeVertexCount(s.path, depth));
    EXPECT_EQ(s.triangles.size(), SubtreeTriangleCount(depth));
  }
  for (int depth = 1; depth <= 6; ++depth) {
    const Subtree s = Generate(planet, Path(), depth);
    EXPECT_EQ(s.vertices.size(), SubtreeVertexCount(Path(), depth));
    EXPECT_EQ(s.triangles.size(), SubtreeTriangleCount(depth));
  }
}

TEST(Subtree, DepthZeroIsTheNodesOwnTriangle) {
  const Planet planet = MakePlanet(7);
  const Path p = *Path::FromString("RCLTTC");
  const Subtree s = Generate(planet, p, 0);
  const NodeCorners corners = ComputeNodeCorners(planet, p);
  ASSERT_EQ(s.triangles.size(), 1u);
  const auto c = Corners(s, 0);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(c[i], corners.vertex[i]);
}

TEST(Subtree, EveryTriangleIsItsLeafNodeComputedAlone) {
  const Planet planet = MakePlanet(11);
  for (const char* text : {"L", "CRT", "TTLCR"}) {
    const Path p = *Path::FromString(text);
    const Subtree s = Generate(planet, p, 4);
    for (size_t i = 0; i < s.triangles.size(); ++i) {
      const Path leaf = LeafPath(p, 4, i);
      ASSERT_EQ(leaf.level(), p.level() + 4);
      const NodeCorners alone = ComputeNodeCorners(planet, leaf);
      const auto c = Corners(s, i);
      for (int k = 0; k < 3; ++k) ASSERT_EQ(c[k], alone.vertex[k]) << leaf.ToString();
    }
  }
}

TEST(Subtree, CutToAChildEqualsTheChildsSubtreeBitForBit) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 40; ++trial) {
    const Planet planet =
        MakePlanet(rng(), 0.3 + 0.7 * (trial % 4) / 3.0, 0.05 + 0.95 * (trial % 3) / 2.0);
    const Path p = RandomPath(rng, static_cast<int>(rng() % 20));
    const int depth = 1 + static_cast<int>(rng() % 6);
    const Subtree whole = Generate(planet, p, depth);
    const size_t per_child = SubtreeTriangleCount(depth - 1);
    for (int x = 0; x < 4; ++x) {
      const Subtree part = Generate(planet, p.child(static_cast<Child>(x)), depth - 1);
      for (size_t i = 0; i < per_child; ++i) {
        ASSERT_EQ(Corners(whole, x * per_child + i), Corners(part, i))
            << p.ToString() << " depth " << depth << " child " << x << " triangle " << i;
      }
    }
  }
}

TEST(Subtree, WholePlanetIsTheUnionOfItsTiles) {
  const Planet planet = MakePlanet(3);
  const int depth = 6;
  const Subtree planet_mesh = Generate(planet, Path(), depth);
  for (int tile_level = 1; tile_level <= 3; ++tile_level) {
    const int tile_depth = depth - tile_level;
    const size_t per_tile = SubtreeTriangleCount(tile_depth);
    for (size_t t = 0; t < SubtreeTriangleCount(tile_level); ++t) {
      const Subtree tile = Generate(planet, LeafPath(Path(), tile_level, t), tile_depth);
      for (size_t i = 0; i < per_tile; ++i) {
        ASSERT_EQ(Corners(planet_mesh, t * per_tile + i), Corners(tile, i));
      }
    }
  }
}

TEST(Subtree, WholePlanetListsEveryVertexOnceAndIsClosed) {
  const Planet planet = MakePlanet(4);
  const Subtree s = Generate(planet, Path(), 5);
  std::set<std::array<double, 3>> positions;
  for (const Vertex& v : s.vertices) positions.insert({v.x, v.y, v.z});
  EXPECT_EQ(positions.size(), s.vertices.size());
  // Closed, consistently wound surface: every directed edge appears once, reversed once.
  std::set<std::pair<uint32_t, uint32_t>> directed;
  for (const Triangle& t : s.triangles) {
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(directed.insert({t[k], t[(k + 1) % 3]}).second);
  }
  for (const auto& [from, to] : directed) EXPECT_TRUE(directed.count({to, from}));
}

// The lattice points along a node's edge, from its first end to its second (bottom b->c,
// left c->a, right a->b).
std::vector<size_t> EdgeIndices(Edge edge, uint32_t n) {
  std::vector<size_t> out;
  for (uint32_t i = 0; i <= n; ++i) {
    switch (edge) {
      case Edge::kBottom:
        out.push_back(LatticeIndex(n, n - i));
        break;
      case Edge::kLeft:
        out.push_back(LatticeIndex(n - i, 0));
        break;
      case Edge::kRight:
        out.push_back(LatticeIndex(i, i));
        break;
    }
  }
  return out;
}

TEST(Subtree, NeighbouringTilesShareTheirEdgeVerticesBitForBit) {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 60; ++trial) {
    const Planet planet = MakePlanet(rng());
    const Path p = RandomPath(rng, 1 + static_cast<int>(rng() % 24));
    const int depth = static_cast<int>(rng() % 6);
    const uint32_t n = uint32_t{1} << depth;
    const Subtree mine = Generate(planet, p, depth);
    for (Edge e : {Edge::kBottom, Edge::kLeft, Edge::kRight}) {
      const Subtree theirs = Generate(planet, p.neighbour(e), depth);
      const auto my_edge = EdgeIndices(e, n);
      const auto their_edge = EdgeIndices(e, n);
      for (uint32_t i = 0; i <= n; ++i) {
        // The shared edge runs the other way round in the neighbour.
        ASSERT_EQ(mine.vertices[my_edge[i]], theirs.vertices[their_edge[n - i]])
            << p.ToString() << " " << EdgeName(e) << " " << i;
      }
    }
  }
}

TEST(Subtree, HeightsStayWithinHalfTheDisplacementRangeOfTheirMorphHeight) {
  const Planet planet = MakePlanet(5, 0.8, 0.6);
  const Path p = *Path::FromString("TC");
  const Subtree s = Generate(planet, p, 6);
  const NodeCorners corners = ComputeNodeCorners(planet, p);
  for (const Vertex& v : s.vertices) {
    const bool is_corner =
        v == corners.vertex[0] || v == corners.vertex[1] || v == corners.vertex[2];
    if (is_corner) continue;
    // A new vertex's node level is at least the tile's, so the range is at most Δh(level).
    EXPECT_LE(std::abs(v.height - v.morph_height), planet.delta_height(p.level()) / 2);
    EXPECT_NEAR(std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z), 1 + v.height, 1e-14);
  }
}

TEST(Subtree, TrianglesWindCounterClockwiseSeenFromOutside) {
  const Planet planet = MakePlanet(6, 0.5, 0.01);
  const Subtree s = Generate(planet, Path(), 6);
  for (size_t i = 0; i < s.triangles.size(); ++i) {
    const auto [a, b, c] = Corners(s, i);
    const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
    const double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
    const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    EXPECT_GT(nx * (a.x + b.x + c.x) + ny * (a.y + b.y + c.y) + nz * (a.z + b.z + c.z), 0) << i;
  }
}

TEST(Subtree, IsIdenticalAcrossRunsAndThreads) {
  const Planet planet = MakePlanet(99);
  const Path p = *Path::FromString("LLCRT");
  const Subtree reference = Generate(planet, p, 7);
  std::vector<Subtree> results(4);
  std::vector<std::thread> threads;
  for (auto& r : results) threads.emplace_back([&] { r = Generate(planet, p, 7); });
  for (auto& t : threads) t.join();
  for (const Subtree& r : results) {
    EXPECT_EQ(r.vertices, reference.vertices);
    EXPECT_EQ(r.triangles, reference.triangles);
  }
}

TEST(Subtree, WorksAtTheMaximumLevel) {
  const Planet planet = MakePlanet(8);
  const Path deep = *Path::FromString(std::string(Path::kMaxLevel - 4, 'C'));
  const Subtree s = Generate(planet, deep, 4);
  std::set<std::array<double, 3>> positions;
  for (const Vertex& v : s.vertices) positions.insert({v.x, v.y, v.z});
  EXPECT_EQ(positions.size(), s.vertices.size());  // float64 still resolves level-30 vertices
  const Subtree leaf = Generate(planet, LeafPath(deep, 4, 17), 0);
  EXPECT_EQ(Corners(s, 17), Corners(leaf, 0));
}

TEST(Subtree, RejectsInvalidDepthsWithAClearStatus) {
  const Planet planet = MakePlanet();
  const Path p = *Path::FromString("CC");
  for (int depth : {-1, -1000, kMaxSubtreeDepth + 1, 1 << 30}) {
    auto s = GenerateSubtree(planet, p, depth);
    ASSERT_FALSE(s.ok()) << depth;
    EXPECT_EQ(s.status().code(), StatusCode::kOutOfRange);
  }
  const Path deep = *Path::FromString(std::string(Path::kMaxLevel - 2, 'T'));
  EXPECT_TRUE(GenerateSubtree(planet, deep, 2).ok());
  EXPECT_FALSE(GenerateSubtree(planet, deep, 3).ok());
  auto root0 = GenerateSubtree(planet, Path(), 0);
  ASSERT_FALSE(root0.ok());
  EXPECT_EQ(root0.status().code(), StatusCode::kInvalidArgument);
}

TEST(Subtree, LeafPathFollowsTheQuadTreeOrder) {
  const Path p = *Path::FromString("R");
  EXPECT_EQ(LeafPath(p, 2, 0).ToString(), "RLL");
  EXPECT_EQ(LeafPath(p, 2, 1).ToString(), "RLT");
  EXPECT_EQ(LeafPath(p, 2, 4).ToString(), "RTL");
  EXPECT_EQ(LeafPath(p, 2, 15).ToString(), "RRR");
  EXPECT_EQ(LeafPath(Path(), 1, 2).ToString(), "C");
}

}  // namespace
}  // namespace planet::generator
