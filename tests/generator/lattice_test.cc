// The lattice graph: the mesh's vertices, its edges as neighbours, the documented ring order.
#include "planet/generator/lattice.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <utility>

#include "planet/generator/subtree.h"

namespace planet::generator {
namespace {

Planet MakePlanet() { return *Planet::Create({42, 0.6, 0.1}); }

TEST(Lattice, VerticesAreTheWholePlanetMeshsInItsOrder) {
  for (int level = 1; level <= 6; ++level) {
    const Lattice lattice = *BuildLattice(MakePlanet(), level);
    const Subtree mesh = *GenerateSubtree(MakePlanet(), Path(), level);
    EXPECT_EQ(lattice.level, level);
    EXPECT_EQ(lattice.vertices, mesh.vertices);
    EXPECT_EQ(lattice.neighbours.size(), SubtreeVertexCount(Path(), level));
  }
}

TEST(Lattice, EveryVertexHasSixNeighboursButTheFourTetrahedronCorners) {
  for (int level = 1; level <= 7; ++level) {
    const Lattice lattice = *BuildLattice(MakePlanet(), level);
    size_t corners = 0;
    for (size_t i = 0; i < lattice.neighbours.size(); ++i) {
      const int degree = lattice.degree(i);
      if (degree == 3) {
        ++corners;
        EXPECT_EQ(lattice.vertices[i].height, 0.0) << "the corners are never displaced";
        for (int k = 3; k < 6; ++k) EXPECT_EQ(lattice.neighbours[i][k], kNoNeighbour);
      }
      for (int k = 0; k < degree; ++k) {
        EXPECT_LT(lattice.neighbours[i][k], lattice.vertices.size());
        EXPECT_NE(lattice.neighbours[i][k], i);
      }
    }
    EXPECT_EQ(corners, 4u) << "level " << level;
  }
}

TEST(Lattice, NeighboursAreExactlyTheMeshEdgesBothWays) {
  const int level = 5;
  const Lattice lattice = *BuildLattice(MakePlanet(), level);
  const Subtree mesh = *GenerateSubtree(MakePlanet(), Path(), level);
  std::set<std::pair<uint32_t, uint32_t>> edges, listed;
  for (const Triangle& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k)
      edges.insert({t[k], t[(k + 1) % 3]}), edges.insert({t[(k + 1) % 3], t[k]});
  }
  for (uint32_t v = 0; v < lattice.neighbours.size(); ++v) {
    for (int k = 0; k < lattice.degree(v); ++k) listed.insert({v, lattice.neighbours[v][k]});
  }
  EXPECT_EQ(listed, edges);
}

TEST(Lattice, RingsRunCounterClockwiseFromTheSmallestNeighbour) {
  const int level = 4;
  const Lattice lattice = *BuildLattice(MakePlanet(), level);
  const Subtree mesh = *GenerateSubtree(MakePlanet(), Path(), level);
  // Every triangle, in each of its rotations: (v, p, q) means q follows p around v.
  std::set<std::array<uint32_t, 3>> turns;
  for (const Triangle& t : mesh.triangles) {
    turns.insert({t[0], t[1], t[2]});
    turns.insert({t[1], t[2], t[0]});
    turns.insert({t[2], t[0], t[1]});
  }
  for (uint32_t v = 0; v < lattice.neighbours.size(); ++v) {
    const auto& ring = lattice.neighbours[v];
    const int degree = lattice.degree(v);
    EXPECT_EQ(*std::min_element(ring.begin(), ring.begin() + degree), ring[0]);
    for (int k = 0; k < degree; ++k) {
      EXPECT_TRUE(turns.count({v, ring[k], ring[(k + 1) % degree]}))
          << "vertex " << v << " slot " << k;
    }
  }
}

TEST(Lattice, LevelOutOfRangeIsAStatus) {
  for (int level : {-1, 0, kMaxLatticeLevel + 1}) {
    auto lattice = BuildLattice(MakePlanet(), level);
    ASSERT_FALSE(lattice.ok());
    EXPECT_EQ(lattice.status().code(), StatusCode::kOutOfRange);
  }
}

}  // namespace
}  // namespace planet::generator
