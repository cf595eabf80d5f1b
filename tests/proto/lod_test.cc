#include "planet/proto/lod.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "planet/generator/bounds.h"
#include "planet/proto/tile.h"

namespace planet::proto {
namespace {

using generator::Path;

generator::Planet Fig9Planet() { return *generator::Planet::Create({0, 0.65, 0.1}); }

Path P(const char* text) { return *Path::FromString(text); }

std::vector<Path> Paths(const std::vector<SelectedNode>& cut) {
  std::vector<Path> paths;
  for (const SelectedNode& node : cut) paths.push_back(node.path);
  return paths;
}

std::array<double, 3> Scaled(const std::array<double, 3>& v, double length) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {v[0] * length / n, v[1] * length / n, v[2] * length / n};
}

TEST(Lod, SelectedCutIsACompleteCoverForRandomCameras) {
  const generator::Planet planet = Fig9Planet();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit;
  for (int i = 0; i < 60; ++i) {
    Camera camera;
    const double altitude = std::exp(std::log(0.0005) + unit(rng) * std::log(8000.0));
    camera.position = Scaled({normal(rng), normal(rng), normal(rng)}, 1 + altitude);
    if (i % 2 == 0) camera.forward = {normal(rng), normal(rng), normal(rng)};
    camera.fov_y_radians = 0.3 + unit(rng) * 1.5;
    LodOptions options;
    options.tile_depth = 3 + i % 4;
    options.max_nodes = 200 + 50 * (i % 7);
    const std::vector<SelectedNode> cut = SelectCut(planet, camera, options);
    const CutCheck check = CheckCut(cut);
    EXPECT_TRUE(check.complete) << i << ": " << check.problem;
    EXPECT_TRUE(check.non_overlapping) << i << ": " << check.problem;
    EXPECT_TRUE(check.restricted) << i << ": " << check.problem;
    EXPECT_TRUE(
        std::is_sorted(cut.begin(), cut.end(), [](auto& a, auto& b) { return a.path < b.path; }));
    for (const SelectedNode& node : cut) {
      EXPECT_GE(node.path.level(), 1);
      EXPECT_LE(node.path.level(), options.max_level);
    }
  }
}

TEST(Lod, RestrictionSplitsTheCoarserSide) {
  const generator::Planet planet = Fig9Planet();
  // Refine one face down to level 4 along one corner: its neighbours across the edges must
  // follow, one level at a time.
  std::vector<SelectedNode> nodes;
  for (const char* face : {"L", "T", "R"}) nodes.push_back({P(face), 0, true});
  Path deep = P("C");
  for (int level = 2; level <= 5; ++level) {
    for (auto child : {generator::Child::kLeft, generator::Child::kTop, generator::Child::kCentre,
                       generator::Child::kRight}) {
      if (child != generator::Child::kTop) nodes.push_back({deep.child(child), 0, true});
    }
    deep = deep.child(generator::Child::kTop);
  }
  nodes.push_back({deep, 0, true});
  ASSERT_TRUE(CheckCut(nodes).complete);
  ASSERT_FALSE(CheckCut(nodes).restricted);
  const std::vector<SelectedNode> cut = RestrictBySplitting(planet, Camera(), LodOptions(), nodes);
  const CutCheck check = CheckCut(cut);
  EXPECT_TRUE(check.crack_free()) << check.problem;
  EXPECT_GT(cut.size(), nodes.size());
  // Nothing already fine is split: the deep node and its siblings stay.
  EXPECT_NE(std::find(Paths(cut).begin(), Paths(cut).end(), deep), Paths(cut).end());
}

TEST(Lod, CheckCutFindsGapsOverlapsAndCracks) {
  EXPECT_TRUE(CheckCut(std::vector<Path>{P("L"), P("T"), P("C"), P("R")}).crack_free());
  const CutCheck gap = CheckCut(std::vector<Path>{P("L"), P("T"), P("C")});
  EXPECT_FALSE(gap.complete);
  EXPECT_TRUE(gap.non_overlapping);
  const CutCheck overlap = CheckCut(std::vector<Path>{P("L"), P("T"), P("C"), P("R"), P("RL")});
  EXPECT_FALSE(overlap.non_overlapping);
  EXPECT_FALSE(overlap.complete);
  const CutCheck twice = CheckCut(std::vector<Path>{P("L"), P("T"), P("C"), P("R"), P("R")});
  EXPECT_FALSE(twice.non_overlapping);
  // Face C split twice at one child: CC's children are level 3, next to faces at level 1.
  std::vector<Path> crack = {P("L"), P("T"), P("R"), P("CL"), P("CT"), P("CR")};
  for (const char* sub : {"CCL", "CCT", "CCC", "CCR"}) crack.push_back(P(sub));
  const CutCheck cracked = CheckCut(crack);
  EXPECT_TRUE(cracked.complete);
  EXPECT_TRUE(cracked.non_overlapping);
  // CC's children touch only CC's siblings (level 2) and each other: still restricted.
  EXPECT_TRUE(cracked.restricted) << cracked.problem;
  std::vector<Path> corner = {P("L"), P("T"), P("R"), P("CC"), P("CT"), P("CR")};
  for (const char* sub : {"CLL", "CLT", "CLC", "CLR"}) corner.push_back(P(sub));
  // CL's left child lies on face C's border: it meets a face, two levels up.
  const CutCheck bad = CheckCut(corner);
  EXPECT_FALSE(bad.restricted);
  EXPECT_FALSE(bad.problem.empty());
}

TEST(Lod, MovingTheCameraCloserNeverCoarsensTheNearestNode) {
  const generator::Planet planet = Fig9Planet();
  const Path target = P("CTLRCCTLRLTRCLTRCL");
  const generator::NodeBounds bounds = generator::ComputeNodeBounds(planet, target);
  LodOptions options;
  options.max_nodes = 1u << 20;  // no budget: the property is about the error alone
  options.max_level = 16;
  int previous = 0;
  for (double radius = 6; radius >= 1.05; radius = 1 + (radius - 1) * 0.7) {
    Camera camera;
    camera.position = Scaled(bounds.center, radius);
    const std::vector<SelectedNode> cut = SelectCut(planet, camera, options);
    int nearest = -1;
    for (const SelectedNode& node : cut) {
      if (node.path.contains(target)) nearest = node.path.level();
    }
    ASSERT_GE(nearest, 1) << "no node of the cut holds the target";
    EXPECT_GE(nearest, previous) << "at radius " << radius;
    previous = nearest;
  }
  EXPECT_GE(previous, 8);
}

TEST(Lod, AFarCameraSelectsFewTiles) {
  const generator::Planet planet = Fig9Planet();
  Camera camera;
  camera.position = {0, 0, 100};
  EXPECT_EQ(Paths(SelectCut(planet, camera, LodOptions())),
            (std::vector<Path>{P("L"), P("T"), P("C"), P("R")}));
  camera.position = {0, 0, 3};
  EXPECT_LT(SelectCut(planet, camera, LodOptions()).size(), 100u);
}

TEST(Lod, TheBudgetBoundsTheCut) {
  const generator::Planet planet = Fig9Planet();
  Camera camera;
  camera.position = Scaled({0.3, -0.2, 0.9}, 1.0005);
  LodOptions options;
  options.max_nodes = 300;
  const std::vector<SelectedNode> cut = SelectCut(planet, camera, options);
  EXPECT_TRUE(CheckCut(cut).crack_free());
  EXPECT_LE(cut.size(), 2 * options.max_nodes);
  EXPECT_GE(cut.size(), options.max_nodes - 3);
}

TEST(Lod, NodesBehindTheHorizonAreNotVisibleAndStayCoarse) {
  const generator::Planet planet = Fig9Planet();
  Camera camera;
  camera.position = {0, 0, 1.01};
  const std::vector<SelectedNode> cut = SelectCut(planet, camera, LodOptions());
  size_t hidden = 0;
  for (const SelectedNode& node : cut) {
    const generator::NodeBounds bounds = generator::ComputeNodeBounds(planet, node.path);
    const double z = bounds.center[2] / std::sqrt(bounds.center[0] * bounds.center[0] +
                                                  bounds.center[1] * bounds.center[1] +
                                                  bounds.center[2] * bounds.center[2]);
    if (!node.visible) {
      ++hidden;
      EXPECT_LT(z, 0.8) << node.path.ToString() << " is near the camera yet hidden";
    }
    if (z > 0.999) {
      EXPECT_TRUE(node.visible) << node.path.ToString();
    }
  }
  EXPECT_GT(hidden, 0u);
}

TEST(Lod, ViewConeCullsWhatIsBehindTheCamera) {
  const generator::Planet planet = Fig9Planet();
  Camera camera;
  camera.position = {0, 0, 2};
  camera.forward = {0, 0, 1};  // looking away from the planet
  const std::vector<SelectedNode> away = SelectCut(planet, camera, LodOptions());
  for (const SelectedNode& node : away) EXPECT_FALSE(node.visible) << node.path.ToString();
  EXPECT_EQ(away.size(), 4u);
  camera.forward = {0, 0, -1};
  EXPECT_GT(SelectCut(planet, camera, LodOptions()).size(), 4u);
}

TEST(Lod, ScreenSpaceErrorFollowsTheFormula) {
  const generator::Planet planet = Fig9Planet();
  Camera camera;
  camera.position = {0, 0, 5};
  LodOptions options;
  const Path path = P("CT");
  const SelectedNode node = EvaluateNode(planet, camera, options, path);
  const generator::NodeBounds bounds = generator::ComputeNodeBounds(planet, path);
  const double dx = 0 - bounds.center[0], dy = 0 - bounds.center[1], dz = 5 - bounds.center[2];
  const double distance = std::sqrt(dx * dx + dy * dy + dz * dz) - bounds.radius;
  const double expected = LeafGeometricError(planet, 2 + options.tile_depth) * 720 /
                          (2 * std::tan(camera.fov_y_radians / 2) * distance);
  EXPECT_NEAR(node.sse, expected, 1e-12 * expected);
}

TEST(Lod, GoldenSmallCut) {
  const generator::Planet planet = Fig9Planet();
  Camera camera;
  camera.position = {0.2, 0.1, 1.8};
  LodOptions options;
  options.max_screen_error_px = 8;
  std::string text;
  for (const SelectedNode& node : SelectCut(planet, camera, options)) {
    text += node.path.ToString() + (node.visible ? "" : "-") + " ";
  }
  EXPECT_EQ(text, "LLL LLT LLC LLR LT LC LR TL TT TC TR C RL RT RC RR ");
}

}  // namespace
}  // namespace planet::proto
