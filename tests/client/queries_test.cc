// LocalQueries answers as the generator (and so as the server) does, and KeepAboveGround keeps a
// camera at least its clearance above the surface straight below it.
#include "planet/client/queries.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace planet::client {
namespace {

generator::Planet MakePlanet() { return *generator::Planet::Create({17, 0.65, 0.1}); }

TEST(ClientQueries, AnswerBitForBitAsTheGenerator) {
  const LocalQueries queries(MakePlanet());
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 20; ++i) {
    const generator::Vec3d d = {normal(rng), normal(rng), normal(rng)};
    auto local = queries.SurfaceAt(d, 20);
    auto direct = generator::SurfaceAt(MakePlanet(), d, 20);
    ASSERT_TRUE(local.ok());
    EXPECT_EQ(local->point, direct->point);
    EXPECT_EQ(local->leaf, direct->leaf);
    const generator::Vec3d origin = {d[0] * 3, d[1] * 3, d[2] * 3};
    const generator::Vec3d down = {-d[0], -d[1], -d[2]};
    auto ray = queries.Raycast(origin, down, 12, std::numeric_limits<double>::infinity());
    ASSERT_TRUE(ray.ok() && ray->has_value());
    EXPECT_EQ((*ray)->distance, (*generator::Raycast(MakePlanet(), origin, down, 12,
                                                     std::numeric_limits<double>::infinity()))
                                    ->distance);
  }
  EXPECT_FALSE(queries.SurfaceAt({0, 0, 0}, 5).ok());
  EXPECT_EQ(queries.Lattice(3)->vertices.size(), 34u);
}

TEST(ClientQueries, BatchAnswersEachDirectionAsSurfaceAt) {
  const LocalQueries queries(MakePlanet());
  std::mt19937_64 rng(4);
  std::normal_distribution<double> normal;
  std::vector<generator::Vec3d> dirs;
  for (int i = 0; i < 11; ++i) dirs.push_back({normal(rng), normal(rng), normal(rng)});
  dirs[5] = {0, 0, 0};
  const auto batch = queries.SurfaceAtBatch(dirs, 20);
  ASSERT_EQ(batch.size(), dirs.size());
  for (size_t i = 0; i < dirs.size(); ++i) {
    auto alone = queries.SurfaceAt(dirs[i], 20);
    ASSERT_EQ(batch[i].ok(), alone.ok()) << i;
    if (!alone.ok()) continue;
    EXPECT_EQ(batch[i]->point, alone->point) << i;
    EXPECT_EQ(batch[i]->leaf, alone->leaf) << i;
  }
  EXPECT_FALSE(batch[5].ok());
}

TEST(ClientQueries, KeepAboveGroundLiftsOnlyLowCameras) {
  const LocalQueries queries(MakePlanet());
  proto::Camera high;
  high.position = {0.3, 2.0, 1.0};
  const auto before = high.position;
  const GroundClearance h = KeepAboveGround(queries, 14, 1e-3, high);
  EXPECT_FALSE(h.lifted);
  EXPECT_EQ(high.position, before);

  proto::Camera low;
  low.position = {0.1, 0.4, -0.2};  // inside the planet
  low.forward = {1, 0, 0};
  const auto ground = queries.SurfaceAt(low.position, 14);  // under the camera before the lift
  ASSERT_TRUE(ground.ok());
  const GroundClearance l = KeepAboveGround(queries, 14, 1e-3, low);
  EXPECT_TRUE(l.lifted);
  EXPECT_EQ(low.forward, (std::array<double, 3>{1, 0, 0}));
  EXPECT_EQ(l.ground_height, ground->height);
  const double radius = std::hypot(low.position[0], low.position[1], low.position[2]);
  EXPECT_NEAR(radius - (1 + ground->height), 1e-3, 1e-12);
  // The lift is radial: the ground under the lifted camera is the same to rounding.
  EXPECT_NEAR(queries.SurfaceAt(low.position, 14)->height, ground->height, 1e-12);
  // Along the same ray from the centre.
  EXPECT_NEAR(low.position[0] / radius, 0.1 / std::sqrt(0.21), 1e-15);
}

}  // namespace
}  // namespace planet::client
