// The renderer's point location (tools/planet/locator.h) against brute force: every leaf's own
// centroid direction must find that leaf, and any direction must land in a leaf that contains it.
#include "locator.h"

#include <cstdint>
#include <random>

#include "gtest/gtest.h"
#include "planet/generator/planet.h"
#include "planet/generator/subtree.h"

namespace planet::tools {
namespace {

using generator::Path;

generator::Subtree Mesh(int level, uint64_t seed) {
  auto planet = generator::Planet::Create({seed, 0.65, 0.1});
  EXPECT_TRUE(planet.ok());
  auto mesh = generator::GenerateSubtree(*planet, Path(), level);
  EXPECT_TRUE(mesh.ok());
  return std::move(mesh).value();
}

TEST(PlanetLocatorTest, EveryLeafCentroidLocatesItsOwnLeaf) {
  for (int level : {1, 2, 5}) {
    const generator::Subtree mesh = Mesh(level, 11);
    const PlanetLocator locator(mesh);
    for (size_t i = 0; i < mesh.triangles.size(); ++i) {
      const auto& t = mesh.triangles[i];
      const Vec3 centroid = Position(mesh.vertices[t[0]]) + Position(mesh.vertices[t[1]]) +
                            Position(mesh.vertices[t[2]]);
      const LeafHit hit = locator.Locate(centroid);
      ASSERT_EQ(hit.triangle, i) << "level " << level << " leaf "
                                 << generator::LeafPath(Path(), level, i).ToString();
      for (double w : hit.weight) EXPECT_GT(w, 0.2);
    }
  }
}

TEST(PlanetLocatorTest, RandomDirectionsLandInALeafThatContainsThem) {
  const generator::Subtree mesh = Mesh(7, 4);
  const PlanetLocator locator(mesh);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> gauss;
  for (int n = 0; n < 20000; ++n) {
    const Vec3 p = Normalize({gauss(rng), gauss(rng), gauss(rng)});
    const LeafHit hit = locator.Locate(p);
    const auto& t = mesh.triangles[hit.triangle];
    const Vec3 a = Normalize(Position(mesh.vertices[t[0]]));
    const Vec3 b = Normalize(Position(mesh.vertices[t[1]]));
    const Vec3 c = Normalize(Position(mesh.vertices[t[2]]));
    // Inside the spherical triangle up to rounding.
    EXPECT_GE(Det(a, b, p), -1e-12);
    EXPECT_GE(Det(b, c, p), -1e-12);
    EXPECT_GE(Det(c, a, p), -1e-12);
    EXPECT_NEAR(hit.weight[0] + hit.weight[1] + hit.weight[2], 1.0, 1e-12);
  }
}

TEST(PlanetLocatorTest, WeightsInterpolateTheCornersAtAVertex) {
  const generator::Subtree mesh = Mesh(4, 2);
  const PlanetLocator locator(mesh);
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const LeafHit hit = locator.Locate(Position(mesh.vertices[v]));
    double height = 0;
    for (int i = 0; i < 3; ++i) {
      height += hit.weight[i] * mesh.vertices[mesh.triangles[hit.triangle][i]].height;
    }
    EXPECT_NEAR(height, mesh.vertices[v].height, 1e-12) << "vertex " << v;
  }
}

}  // namespace
}  // namespace planet::tools
