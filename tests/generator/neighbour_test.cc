// The paper's three-adjacency rules (§4.1, Table 3) checked against geometry: a neighbour across
// an edge must share exactly that edge's two vertices.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <vector>

#include "planet/generator/path.h"
#include "planet/generator/planet.h"
#include "planet/generator/vertex.h"

namespace planet::generator {
namespace {

constexpr Edge kEdges[] = {Edge::kBottom, Edge::kLeft, Edge::kRight};

// The corner indices (into a, b, c) at the two ends of each edge: bottom b-c, left c-a, right a-b.
constexpr int kEdgeEnds[3][2] = {{1, 2}, {2, 0}, {0, 1}};

std::vector<Path> AllPathsAtLevel(int level) {
  std::vector<Path> paths = {Path()};
  for (int l = 0; l < level; ++l) {
    std::vector<Path> next;
    for (Path p : paths)
      for (int c = 0; c < 4; ++c) next.push_back(p.child(static_cast<Child>(c)));
    paths = std::move(next);
  }
  return paths;
}

Planet DefaultPlanet() { return *Planet::Create(PlanetParams{}); }

TEST(Neighbour, SharesExactlyTheEdgeVerticesUpToLevelSix) {
  const Planet planet = DefaultPlanet();
  for (int level = 1; level <= 6; ++level) {
    for (Path p : AllPathsAtLevel(level)) {
      const NodeCorners mine = ComputeNodeCorners(planet, p);
      for (Edge e : kEdges) {
        const Path n = p.neighbour(e);
        ASSERT_EQ(n.level(), p.level());
        ASSERT_NE(n, p) << p.ToString();
        const NodeCorners theirs = ComputeNodeCorners(planet, n);
        const int* ends = kEdgeEnds[static_cast<int>(e)];
        // Same edge name on both sides, traversed in opposite directions (consistent winding).
        EXPECT_EQ(mine.key[ends[0]], theirs.key[ends[1]])
            << p.ToString() << " " << EdgeName(e) << " " << n.ToString();
        EXPECT_EQ(mine.key[ends[1]], theirs.key[ends[0]])
            << p.ToString() << " " << EdgeName(e) << " " << n.ToString();
        // Exactly two shared vertices: the third corners differ.
        const int third = 3 - ends[0] - ends[1];
        EXPECT_FALSE(mine.key[third] == theirs.key[third]);
        // And the shared vertices are bit-identical in position and height.
        EXPECT_EQ(mine.vertex[ends[0]], theirs.vertex[ends[1]]);
        EXPECT_EQ(mine.vertex[ends[1]], theirs.vertex[ends[0]]);
      }
    }
  }
}

TEST(Neighbour, IsSymmetricForEveryEdgeUpToLevelSix) {
  for (int level = 1; level <= 6; ++level) {
    for (Path p : AllPathsAtLevel(level)) {
      for (Edge e : kEdges) EXPECT_EQ(p.neighbour(e).neighbour(e), p) << p.ToString();
    }
  }
}

TEST(Neighbour, EveryEdgeOfALevelHasExactlyTwoTriangles) {
  const Planet planet = DefaultPlanet();
  for (int level = 1; level <= 5; ++level) {
    std::map<std::pair<std::array<uint32_t, 4>, std::array<uint32_t, 4>>, int> edge_uses;
    const auto paths = AllPathsAtLevel(level);
    for (Path p : paths) {
      const NodeCorners c = ComputeNodeCorners(planet, p);
      for (const auto& ends : kEdgeEnds) {
        auto x = c.key[ends[0]].w, y = c.key[ends[1]].w;
        if (y < x) std::swap(x, y);
        ++edge_uses[{x, y}];
      }
    }
    EXPECT_EQ(edge_uses.size(), paths.size() * 3 / 2);
    for (const auto& [edge, uses] : edge_uses) EXPECT_EQ(uses, 2);
  }
}

TEST(Neighbour, PaperExampleCCLLLLeftIsCRTTTAsInFigure8) {
  // The paper's text spells the result "CCTTT", but its own rule (C->R at the common ancestor)
  // and Fig. 8, which labels the node beside CCLLL as CRTTT, give CRTTT; geometry agrees.
  const Path p = *Path::FromString("CCLLL");
  EXPECT_EQ(p.left().ToString(), "CRTTT");
  EXPECT_EQ(p.left().left(), p);
}

TEST(Neighbour, RootFacesFoldAsTheNetOfFigure6) {
  auto n = [](const char* s, Edge e) { return Path::FromString(s)->neighbour(e).ToString(); };
  EXPECT_EQ(n("L", Edge::kLeft), "T");
  EXPECT_EQ(n("T", Edge::kRight), "R");
  EXPECT_EQ(n("L", Edge::kBottom), "R");
  EXPECT_EQ(n("C", Edge::kBottom), "T");
  EXPECT_EQ(n("C", Edge::kLeft), "R");
  EXPECT_EQ(n("C", Edge::kRight), "L");
}

}  // namespace
}  // namespace planet::generator
