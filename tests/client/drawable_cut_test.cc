#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <unordered_set>

#include "planet/client/client.h"

namespace planet::client {
namespace {

std::vector<Path> PathsOf(const std::vector<proto::SelectedNode>& cut) {
  std::vector<Path> paths;
  for (const auto& node : cut) paths.push_back(node.path);
  return paths;
}

// Random restricted cuts, and random sets of loaded tiles (the faces always, and every other node
// of the cut or above it with some probability).
TEST(DrawableCut, IsACompleteRestrictedCoverOfLoadedTiles) {
  const generator::Planet planet = *generator::Planet::Create({});
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit;
  for (int i = 0; i < 40; ++i) {
    proto::Camera camera;
    const double altitude = 0.001 * std::pow(1000.0, unit(rng));
    const double n = 1 + altitude;
    std::array<double, 3> d = {normal(rng), normal(rng), normal(rng)};
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    camera.position = {d[0] * n / len, d[1] * n / len, d[2] * n / len};
    proto::LodOptions options;
    options.max_nodes = 300;
    const std::vector<Path> selected = PathsOf(proto::SelectCut(planet, camera, options));
    std::unordered_set<Path> loaded;
    const double p = unit(rng);
    for (Path path : selected) {
      for (int level = 1; level <= path.level(); ++level) {
        if (level == 1 || unit(rng) < p) loaded.insert(path.ancestor(level));
      }
    }
    const std::vector<Path> drawn =
        DrawableCut(selected, [&](Path path) { return loaded.count(path) != 0; });
    const proto::CutCheck check = proto::CheckCut(drawn);
    EXPECT_TRUE(check.crack_free()) << i << ": " << check.problem;
    for (Path path : drawn) EXPECT_TRUE(loaded.count(path) != 0) << path.ToString();
  }
}

TEST(DrawableCut, IsTheSelectedCutWhenEverythingIsLoaded) {
  const generator::Planet planet = *generator::Planet::Create({});
  proto::Camera camera;
  camera.position = {0.1, 0.2, 1.02};
  const std::vector<Path> selected = PathsOf(proto::SelectCut(planet, camera, {}));
  EXPECT_EQ(DrawableCut(selected, [](Path) { return true; }), selected);
}

TEST(DrawableCut, FallsBackToTheFacesWithNothingElseLoaded) {
  const generator::Planet planet = *generator::Planet::Create({});
  proto::Camera camera;
  camera.position = {0.1, 0.2, 1.02};
  const std::vector<Path> selected = PathsOf(proto::SelectCut(planet, camera, {}));
  const std::vector<Path> drawn =
      DrawableCut(selected, [](Path path) { return path.level() == 1; });
  EXPECT_EQ(drawn.size(), 4u);
}

}  // namespace
}  // namespace planet::client
