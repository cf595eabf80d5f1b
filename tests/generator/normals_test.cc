// Vertex normals: the normalised sum of the face normals of every leaf around a vertex at the
// subtree's leaf level, in increasing path id, so that every tile holding a vertex (a neighbour,
// a larger tile, the whole planet) computes the same bits for it.
#include "planet/generator/normals.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "planet/generator/path.h"
#include "planet/generator/planet.h"
#include "planet/generator/subtree.h"
#include "planet/generator/vertex.h"

namespace planet::generator {
namespace {

using Key = std::array<uint32_t, 4>;
using Bits = std::array<uint64_t, 3>;

constexpr Edge kEdges[] = {Edge::kBottom, Edge::kLeft, Edge::kRight};

Planet MakePlanet(uint64_t seed = 0, double roughness = 0.65, double variance = 0.1) {
  return *Planet::Create(PlanetParams{seed, roughness, variance});
}

// A spread of planets: the paper's, a rough one and the roughest allowed.
std::vector<Planet> Planets() {
  return {MakePlanet(0), MakePlanet(7, 0.9, 0.5), MakePlanet(123, 1, 1)};
}

Path RandomPath(std::mt19937_64& rng, int level) {
  Path p;
  for (int i = 0; i < level; ++i) p = p.child(static_cast<Child>(rng() % 4));
  return p;
}

Path Repeat(Child first, Child then, int level) {
  Path p = Path().child(first);
  for (int i = 1; i < level; ++i) p = p.child(then);
  return p;
}

Subtree Generate(const Planet& planet, Path path, int depth) {
  auto subtree = GenerateSubtree(planet, path, depth);
  EXPECT_TRUE(subtree.ok()) << subtree.status().ToString();
  return std::move(subtree).value();
}

Bits ToBits(const Normal& n) {
  return {std::bit_cast<uint64_t>(n[0]), std::bit_cast<uint64_t>(n[1]),
          std::bit_cast<uint64_t>(n[2])};
}

// The lattice key of every vertex of a subtree.
std::vector<Key> VertexKeys(const Planet& planet, const Subtree& s) {
  std::vector<Key> keys(s.vertices.size());
  if (s.path.is_root()) {
    for (size_t i = 0; i < s.triangles.size(); ++i) {
      const NodeCorners c = ComputeNodeCorners(planet, LeafPath(s.path, s.depth, i));
      for (int k = 0; k < 3; ++k) keys[s.triangles[i][k]] = c.key[k].w;
    }
    return keys;
  }
  const NodeCorners c = ComputeNodeCorners(planet, s.path);
  const uint64_t n = uint64_t{1} << s.depth;
  for (uint64_t r = 0; r <= n; ++r) {
    for (uint64_t k = 0; k <= r; ++k) {
      Key& w = keys[LatticeIndex(static_cast<uint32_t>(r), static_cast<uint32_t>(k))];
      for (int i = 0; i < 4; ++i) {
        w[i] = static_cast<uint32_t>(
            ((n - r) * c.key[0].w[i] + (r - k) * c.key[2].w[i] + k * c.key[1].w[i]) >> s.depth);
      }
    }
  }
  return keys;
}

// The normals of a subtree by vertex key, as bits.
std::map<Key, Bits> KeyedNormals(const Planet& planet, Path path, int depth) {
  const Subtree s = Generate(planet, path, depth);
  const std::vector<Normal> normals = ComputeVertexNormals(planet, s);
  EXPECT_EQ(normals.size(), s.vertices.size());
  const std::vector<Key> keys = VertexKeys(planet, s);
  std::map<Key, Bits> out;
  for (size_t i = 0; i < keys.size(); ++i) out[keys[i]] = ToBits(normals[i]);
  return out;
}

// The reference arithmetic, written independently of the library. One operation per statement so
// that no compiler contracts a product and a sum into a fused multiply-add.
Normal ReferenceFaceNormal(const NodeCorners& c) {
  const Vertex &a = c.vertex[0], &b = c.vertex[1], &p = c.vertex[2];
  const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
  const double vx = p.x - a.x, vy = p.y - a.y, vz = p.z - a.z;
  const double x1 = uy * vz, x2 = uz * vy;
  const double y1 = uz * vx, y2 = ux * vz;
  const double z1 = ux * vy, z2 = uy * vx;
  return {x1 - x2, y1 - y2, z1 - z2};
}

struct LeafFace {
  uint64_t id;
  Normal face;
};

Bits ReferenceNormal(std::vector<LeafFace> leaves) {
  std::sort(leaves.begin(), leaves.end(),
            [](const LeafFace& x, const LeafFace& y) { return x.id < y.id; });
  Normal sum{0, 0, 0};
  for (const LeafFace& leaf : leaves) {
    for (int i = 0; i < 3; ++i) sum[i] += leaf.face[i];
  }
  const double xx = sum[0] * sum[0], yy = sum[1] * sum[1], zz = sum[2] * sum[2];
  const double xy = xx + yy;
  const double length = std::sqrt(xy + zz);
  EXPECT_GT(length, 0);
  const double inverse = 1.0 / length;  // one division, three products (normals.h)
  return ToBits({sum[0] * inverse, sum[1] * inverse, sum[2] * inverse});
}

// Every leaf of the whole planet at `level`, grouped by vertex: the brute-force definition.
std::map<Key, std::vector<LeafFace>> LeavesAroundEveryVertex(const Planet& planet, int level) {
  std::map<Key, std::vector<LeafFace>> around;
  for (size_t i = 0; i < SubtreeTriangleCount(level); ++i) {
    const Path leaf = LeafPath(Path(), level, i);
    const NodeCorners c = ComputeNodeCorners(planet, leaf);
    for (int k = 0; k < 3; ++k) around[c.key[k].w].push_back({leaf.id(), ReferenceFaceNormal(c)});
  }
  return around;
}

// The nodes of `start`'s level within `steps` edge crossings of it whose corners include `key`:
// a local brute force for deep levels (every node around a vertex is within 3 crossings).
std::vector<LeafFace> NodesAround(const Planet& planet, Path start, const Key& key, int steps = 3) {
  std::set<Path> seen = {start};
  std::vector<Path> frontier = {start};
  for (int s = 0; s < steps; ++s) {
    std::vector<Path> next;
    for (Path p : frontier) {
      for (Edge e : kEdges) {
        if (seen.insert(p.neighbour(e)).second) next.push_back(p.neighbour(e));
      }
    }
    frontier = std::move(next);
  }
  std::vector<LeafFace> out;
  for (Path p : seen) {
    const NodeCorners c = ComputeNodeCorners(planet, p);
    for (int k = 0; k < 3; ++k) {
      if (c.key[k].w == key) out.push_back({p.id(), ReferenceFaceNormal(c)});
    }
  }
  return out;
}

bool IsTetrahedronVertex(const Key& key) {
  return std::count(key.begin(), key.end(), kLatticeOne) == 1;
}

TEST(Normals, TriangleIndexOrderIsPathIdOrder) {
  std::mt19937_64 rng(1);
  for (int depth = 0; depth <= 6; ++depth) {
    const Path p = RandomPath(rng, 1 + static_cast<int>(rng() % 20));
    for (size_t i = 1; i < SubtreeTriangleCount(depth); ++i) {
      ASSERT_LT(LeafPath(p, depth, i - 1).id(), LeafPath(p, depth, i).id());
    }
  }
  for (int depth = 1; depth <= 6; ++depth) {
    for (size_t i = 1; i < SubtreeTriangleCount(depth); ++i) {
      ASSERT_LT(LeafPath(Path(), depth, i - 1).id(), LeafPath(Path(), depth, i).id());
    }
  }
}

TEST(Normals, SharedVertexGetsBitIdenticalNormalFromEveryTileAroundIt) {
  std::mt19937_64 rng(2);
  for (const Planet& planet : Planets()) {
    for (int level : {1, 2, 3, 4, 7, 12, 18, 25}) {
      // Random nodes, and nodes with a corner on a tetrahedron vertex or edge.
      const std::vector<Path> paths = {RandomPath(rng, level), RandomPath(rng, level),
                                       Repeat(Child::kTop, Child::kTop, level),
                                       Repeat(Child::kCentre, Child::kLeft, level),
                                       Repeat(Child::kRight, Child::kCentre, level)};
      for (Path p : paths) {
        const NodeCorners mine = ComputeNodeCorners(planet, p);
        // The ring: every node of the level that shares a corner with p.
        std::set<Path> ring;
        for (int i = 0; i < 3; ++i) {
          const std::vector<LeafFace> around = NodesAround(planet, p, mine.key[i].w);
          EXPECT_EQ(around.size(), IsTetrahedronVertex(mine.key[i].w) ? 3u : 6u) << p.ToString();
          for (const LeafFace& node : around) ring.insert(*Path::FromId(node.id));
        }
        for (Edge e : kEdges) ASSERT_TRUE(ring.count(p.neighbour(e)));
        for (int depth = 0; depth <= 5 && level + depth <= Path::kMaxLevel; ++depth) {
          std::map<Key, std::pair<Bits, Path>> first;
          int shared = 0;
          for (Path tile : ring) {
            for (const auto& [key, bits] : KeyedNormals(planet, tile, depth)) {
              const auto [it, inserted] = first.try_emplace(key, bits, tile);
              if (inserted) continue;
              ++shared;
              ASSERT_EQ(it->second.first, bits)
                  << "tiles " << it->second.second.ToString() << " and " << tile.ToString()
                  << " at depth " << depth << ", seed " << planet.params().seed;
            }
          }
          EXPECT_GE(shared, 3 * ((1 << depth) + 1));  // at least p's three edges
        }
      }
    }
  }
}

TEST(Normals, TileEqualsItsParentTileWithTheSameLeafLevel) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 40; ++trial) {
    const std::vector<Planet> planets = Planets();
    const Planet& planet = planets[trial % planets.size()];
    const Path p = RandomPath(rng, 1 + static_cast<int>(rng() % 22));
    const int depth = 1 + static_cast<int>(rng() % 6);
    const std::map<Key, Bits> parent = KeyedNormals(planet, p, depth);
    for (int x = 0; x < 4; ++x) {
      const Path child = p.child(static_cast<Child>(x));
      for (const auto& [key, bits] : KeyedNormals(planet, child, depth - 1)) {
        const auto it = parent.find(key);
        ASSERT_NE(it, parent.end());
        ASSERT_EQ(it->second, bits) << child.ToString() << " depth " << depth - 1;
      }
    }
  }
}

TEST(Normals, TilesEqualTheWholePlanet) {
  for (const Planet& planet : Planets()) {
    const int depth = 6;
    const std::map<Key, Bits> whole = KeyedNormals(planet, Path(), depth);
    EXPECT_EQ(whole.size(), SubtreeVertexCount(Path(), depth));
    for (int level = 1; level <= depth; ++level) {
      // All tiles of the first three levels, a sample below.
      const size_t count = SubtreeTriangleCount(level);
      const size_t stride = level <= 3 ? 1 : count / 37 + 1;
      for (size_t t = 0; t < count; t += stride) {
        const Path tile = LeafPath(Path(), level, t);
        for (const auto& [key, bits] : KeyedNormals(planet, tile, depth - level)) {
          ASSERT_EQ(whole.at(key), bits) << tile.ToString();
        }
      }
    }
  }
}

TEST(Normals, MatchTheBruteForceSumOverThePlanetsLeavesInPathIdOrder) {
  for (const Planet& planet : Planets()) {
    const int level = 5;
    std::map<Key, Bits> expected;
    for (const auto& [key, leaves] : LeavesAroundEveryVertex(planet, level)) {
      expected[key] = ReferenceNormal(leaves);
    }
    for (const auto& [key, bits] : KeyedNormals(planet, Path(), level)) {
      ASSERT_EQ(expected.at(key), bits) << "whole planet";
    }
    for (int tile_level = 1; tile_level <= level; ++tile_level) {
      const size_t count = SubtreeTriangleCount(tile_level);
      const size_t stride = tile_level <= 3 ? 1 : count / 29 + 1;
      for (size_t t = 0; t < count; t += stride) {
        const Path tile = LeafPath(Path(), tile_level, t);
        for (const auto& [key, bits] : KeyedNormals(planet, tile, level - tile_level)) {
          ASSERT_EQ(expected.at(key), bits) << tile.ToString();
        }
      }
    }
  }
}

TEST(Normals, MatchALocalBruteForceAtDeepLevels) {
  std::mt19937_64 rng(4);
  for (const Planet& planet : Planets()) {
    for (int level : {6, 11, 17, 24, 27}) {
      const Path p = RandomPath(rng, level);
      const int depth = 3;
      const Subtree s = Generate(planet, p, depth);
      const std::vector<Normal> normals = ComputeVertexNormals(planet, s);
      const std::vector<Key> keys = VertexKeys(planet, s);
      std::vector<bool> done(keys.size(), false);
      for (size_t i = 0; i < s.triangles.size(); ++i) {
        for (uint32_t v : s.triangles[i]) {
          if (done[v]) continue;
          done[v] = true;
          const std::vector<LeafFace> around = NodesAround(planet, LeafPath(p, depth, i), keys[v]);
          EXPECT_EQ(around.size(), IsTetrahedronVertex(keys[v]) ? 3u : 6u);
          ASSERT_EQ(ReferenceNormal(around), ToBits(normals[v])) << p.ToString() << " vertex " << v;
        }
      }
    }
  }
}

TEST(Normals, AtTheFourTetrahedronCornersExactlyThreeLeavesAreSummed) {
  // Brute force over the whole planet: 3 leaves at the tetrahedron's vertices, 6 elsewhere.
  const Planet planet = MakePlanet(5);
  int corners = 0;
  for (const auto& [key, leaves] : LeavesAroundEveryVertex(planet, 4)) {
    const bool tetrahedron = IsTetrahedronVertex(key);
    corners += tetrahedron;
    EXPECT_EQ(leaves.size(), tetrahedron ? 3u : 6u);
  }
  EXPECT_EQ(corners, 4);

  // Deep down: the leaves at tetrahedron vertex t are the corner leaves (T..T at a, R..R at b,
  // L..L at c) of the three faces that have t as a corner, face letter first (paper Table 1).
  constexpr int kFaceCorners[4][3] = {{2, 1, 0}, {0, 3, 2}, {1, 2, 3}, {3, 0, 1}};
  constexpr Child kCornerChild[3] = {Child::kTop, Child::kRight, Child::kLeft};
  const size_t n = 4;  // tile depth 2
  const size_t kCornerIndex[3] = {0, LatticeIndex(n, n), LatticeIndex(n, 0)};
  for (int level : {3, 10, 20, 28}) {
    for (int t = 0; t < 4; ++t) {
      std::vector<LeafFace> leaves;
      std::vector<std::pair<Path, int>> tiles;  // each face's tile at t, and t's corner in it
      for (int face = 0; face < 4; ++face) {
        for (int i = 0; i < 3; ++i) {
          if (kFaceCorners[face][i] != t) continue;
          const Child f = static_cast<Child>(face);
          const Path leaf = Repeat(f, kCornerChild[i], level + 2);
          leaves.push_back({leaf.id(), ReferenceFaceNormal(ComputeNodeCorners(planet, leaf))});
          tiles.emplace_back(Repeat(f, kCornerChild[i], level), i);
        }
      }
      ASSERT_EQ(leaves.size(), 3u);
      const Bits expected = ReferenceNormal(leaves);
      for (const auto& [tile, corner] : tiles) {
        const Subtree s = Generate(planet, tile, 2);
        EXPECT_EQ(ToBits(ComputeVertexNormals(planet, s)[kCornerIndex[corner]]), expected)
            << tile.ToString();
      }
    }
  }
}

TEST(Normals, AreUnitLengthAndPointOutwardOnAGentlePlanet) {
  const Planet planet = MakePlanet(9, 0.5, 0.02);
  std::mt19937_64 rng(5);
  std::vector<std::pair<Path, int>> subtrees = {{Path(), 7}};
  for (int level : {1, 2, 5, 9, 16, 24}) subtrees.emplace_back(RandomPath(rng, level), 6);
  for (const auto& [path, depth] : subtrees) {
    const Subtree s = Generate(planet, path, depth);
    const std::vector<Normal> normals = ComputeVertexNormals(planet, s);
    for (size_t i = 0; i < normals.size(); ++i) {
      const Normal& n = normals[i];
      const Vertex& v = s.vertices[i];
      EXPECT_NEAR(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), 1.0, 1e-15);
      EXPECT_GT(n[0] * v.x + n[1] * v.y + n[2] * v.z, 0) << path.ToString() << " vertex " << i;
    }
  }
}

}  // namespace
}  // namespace planet::generator
