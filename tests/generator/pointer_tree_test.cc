// The paper's own algorithm (PointerTree: Algorithms 1-4, neighbour lookup by path) against the
// direct generator: the same mesh bit for bit, and every vertex made once and shared by pointer.
#include "planet/generator/pointer_tree.h"

#include <gtest/gtest.h>

#include <climits>
#include <cstring>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "planet/generator/planet.h"
#include "planet/generator/subtree.h"
#include "planet/generator/vertex.h"

namespace planet::generator {
namespace {

// The paper's Fig. 9 planet, a rougher one, and the extremes of the allowed range (R = V = 1).
const PlanetParams kParamSets[] = {
    {0, 0.65, 0.1},
    {20130101, 0.5, 0.3},
    {0xfeedfacecafebeefULL, 1.0, 1.0},
};

Planet MakePlanet(const PlanetParams& params) { return *Planet::Create(params); }

// The tree whose leaves are at `levels` (the paper's N = levels - 1 subdivisions).
PointerTree BuildTree(const Planet& planet, int levels) {
  StatusOr<PointerTree> tree = PointerTree::Build(planet, levels - 1);
  EXPECT_TRUE(tree.ok()) << tree.status().ToString();
  return std::move(tree).value();
}

// Bit-for-bit equality of the vertex arrays (Vertex::operator== would accept 0.0 == -0.0).
bool SameBits(const std::vector<Vertex>& x, const std::vector<Vertex>& y) {
  return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(Vertex)) == 0;
}

size_t PlanetVertexCount(int levels) { return (size_t{1} << (2 * levels)) / 2 + 2; }

TEST(PointerTree, MatchesDirectGeneratorBitForBitAtLevelsOneToSix) {
  for (const PlanetParams& params : kParamSets) {
    const Planet planet = MakePlanet(params);
    for (int levels = 1; levels <= 6; ++levels) {
      SCOPED_TRACE("seed " + std::to_string(params.seed) + ", levels " + std::to_string(levels));
      const Subtree tree = BuildTree(planet, levels).ToSubtree();
      const StatusOr<Subtree> direct = GenerateSubtree(planet, Path(), levels);
      ASSERT_TRUE(direct.ok()) << direct.status().ToString();
      EXPECT_EQ(tree.path, direct->path);
      EXPECT_EQ(tree.depth, direct->depth);
      ASSERT_EQ(tree.vertices.size(), direct->vertices.size());
      EXPECT_TRUE(tree.vertices == direct->vertices);
      EXPECT_TRUE(SameBits(tree.vertices, direct->vertices));
      EXPECT_TRUE(tree.triangles == direct->triangles);
    }
  }
}

TEST(PointerTree, MatchesDirectGeneratorBitForBitAtLevelEight) {
  const Planet planet = MakePlanet(kParamSets[0]);
  const Subtree tree = BuildTree(planet, 8).ToSubtree();
  const StatusOr<Subtree> direct = GenerateSubtree(planet, Path(), 8);
  ASSERT_TRUE(direct.ok());
  EXPECT_TRUE(SameBits(tree.vertices, direct->vertices));
  EXPECT_TRUE(tree.triangles == direct->triangles);
}

TEST(PointerTree, DifferentSeedsGiveDifferentPlanets) {
  // Guards the comparison above against passing trivially (e.g. no displacement at all).
  const Subtree x = BuildTree(MakePlanet({1, 0.65, 0.1}), 4).ToSubtree();
  const Subtree y = BuildTree(MakePlanet({2, 0.65, 0.1}), 4).ToSubtree();
  EXPECT_TRUE(x.triangles == y.triangles);
  EXPECT_FALSE(x.vertices == y.vertices);
}

TEST(PointerTree, AllocatesOneVertexObjectPerPlanetVertexAtLevelsOneToEight) {
  // 4^N leaves with 3 corners each, every vertex shared (Euler: V = F / 2 + 2). Were a neighbour
  // lookup to miss, the edge vertex would be made twice and the count would exceed this.
  const Planet planet = MakePlanet(kParamSets[1]);
  for (int levels = 1; levels <= 8; ++levels) {
    const PointerTree tree = BuildTree(planet, levels);
    EXPECT_EQ(tree.leaf_level(), levels);
    EXPECT_EQ(tree.subdivisions(), levels - 1);
    EXPECT_EQ(tree.vertex_count(), PlanetVertexCount(levels)) << "levels " << levels;
    EXPECT_EQ(tree.vertex_count(), SubtreeVertexCount(Path(), levels));
    EXPECT_EQ(tree.ToSubtree().vertices.size(), tree.vertex_count());
  }
}

TEST(PointerTree, EachVertexObjectIsSharedBySixLeavesOrThreeAtTheTetrahedronCorners) {
  // ToSubtree numbers the vertex objects themselves, so counting the triangles that use an index
  // counts the leaves that point at one object. Around a vertex inside a face or on a face's edge
  // the flat lattice has six triangles; at a corner of the tetrahedron three faces meet, one
  // triangle each (the paper's "five" is the icosahedron's number). 4 * 3 + (V - 4) * 6 = 3 * F.
  const Planet planet = MakePlanet(kParamSets[0]);
  for (int levels = 1; levels <= 7; ++levels) {
    SCOPED_TRACE("levels " + std::to_string(levels));
    const Subtree mesh = BuildTree(planet, levels).ToSubtree();
    std::vector<int> uses(mesh.vertices.size(), 0);
    for (const Triangle& t : mesh.triangles) {
      for (uint32_t v : t) ++uses[v];
    }
    std::map<int, int> histogram;
    for (size_t v = 0; v < uses.size(); ++v) {
      ++histogram[uses[v]];
      if (uses[v] == 3) {
        bool is_corner = false;
        for (int i = 0; i < 4; ++i) is_corner |= mesh.vertices[v] == TetrahedronVertex(i);
        EXPECT_TRUE(is_corner) << "vertex " << v;
      }
    }
    const std::map<int, int> expected =
        levels == 1 ? std::map<int, int>{{3, 4}}
                    : std::map<int, int>{{3, 4}, {6, static_cast<int>(uses.size()) - 4}};
    EXPECT_EQ(histogram, expected);
  }
}

TEST(PointerTree, LevelOneIsTheTetrahedronOfTables1And2) {
  // Algorithm 1: the root's children L, T, C, R are the faces (c, b, a), (a, d, c), (b, c, d),
  // (d, a, b) of Table 1, with the undisplaced vertices of Table 2.
  constexpr int kFaces[4][3] = {{2, 1, 0}, {0, 3, 2}, {1, 2, 3}, {3, 0, 1}};
  const Subtree mesh = BuildTree(MakePlanet(kParamSets[2]), 1).ToSubtree();
  ASSERT_EQ(mesh.vertices.size(), 4u);
  ASSERT_EQ(mesh.triangles.size(), 4u);
  for (int face = 0; face < 4; ++face) {
    for (int corner = 0; corner < 3; ++corner) {
      EXPECT_EQ(mesh.vertices[mesh.triangles[face][corner]],
                TetrahedronVertex(kFaces[face][corner]))
          << "face " << face << " corner " << corner;
    }
  }
}

TEST(PointerTree, RejectsSubdivisionsOutsideZeroToMaxSubtreeDepthMinusOneWithAnError) {
  const Planet planet = MakePlanet(kParamSets[0]);
  for (int subdivisions : {-1, kMaxSubtreeDepth, 31, INT_MIN, INT_MAX}) {
    const StatusOr<PointerTree> tree = PointerTree::Build(planet, subdivisions);
    ASSERT_FALSE(tree.ok()) << "subdivisions " << subdivisions;
    EXPECT_EQ(tree.status().code(), StatusCode::kOutOfRange);
    EXPECT_NE(tree.status().message().find(std::to_string(kMaxSubtreeDepth - 1)),
              std::string::npos);
  }
}

TEST(PointerTree, MovedTreeKeepsItsLeaves) {
  const Planet planet = MakePlanet(kParamSets[1]);
  PointerTree tree = BuildTree(planet, 3);
  const Subtree before = tree.ToSubtree();
  PointerTree moved = std::move(tree);
  EXPECT_EQ(moved.leaf_level(), 3);
  EXPECT_TRUE(moved.ToSubtree().vertices == before.vertices);
  tree = std::move(moved);  // assigning to a moved-from tree is allowed
  EXPECT_TRUE(tree.ToSubtree().triangles == before.triangles);
}

}  // namespace
}  // namespace planet::generator
