// SurfaceAtBatch against SurfaceAt, entry by entry and bit for bit: random directions of any
// length, directions along mesh edges and vertices (where rounding decides between leaves), the
// tetrahedron's corners, batches of every size around the lane count, and bad entries mixed in.
// SurfaceAt itself is checked against the generated meshes in surface_test.cc.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "planet/generator/surface.h"
#include "planet/generator/vertex.h"

namespace planet::generator {
namespace {

Vec3d Position(const Vertex& v) { return {v.x, v.y, v.z}; }

// Bitwise equality, so that -0 differs from 0 and a NaN equals itself.
bool SameBits(const Vec3d& p, const Vec3d& q) {
  for (int i = 0; i < 3; ++i) {
    if (std::bit_cast<uint64_t>(p[i]) != std::bit_cast<uint64_t>(q[i])) return false;
  }
  return true;
}

void ExpectSameAnswer(const StatusOr<SurfacePoint>& batch, const StatusOr<SurfacePoint>& alone,
                      size_t i) {
  ASSERT_EQ(batch.ok(), alone.ok()) << "entry " << i;
  if (!alone.ok()) {
    EXPECT_EQ(batch.status().code(), alone.status().code()) << "entry " << i;
    EXPECT_EQ(batch.status().message(), alone.status().message()) << "entry " << i;
    return;
  }
  EXPECT_EQ(batch->leaf, alone->leaf) << "entry " << i;
  EXPECT_TRUE(SameBits(batch->point, alone->point)) << "entry " << i;
  EXPECT_EQ(std::bit_cast<uint64_t>(batch->height), std::bit_cast<uint64_t>(alone->height))
      << "entry " << i;
  EXPECT_TRUE(SameBits(batch->normal, alone->normal)) << "entry " << i;
}

void ExpectBatchEqualsSurfaceAt(const Planet& planet, const std::vector<Vec3d>& dirs, int level) {
  const std::vector<StatusOr<SurfacePoint>> batch = SurfaceAtBatch(planet, dirs, level);
  ASSERT_EQ(batch.size(), dirs.size());
  for (size_t i = 0; i < dirs.size(); ++i) {
    ExpectSameAnswer(batch[i], SurfaceAt(planet, dirs[i], level), i);
  }
}

// Directions where the descent's choices are hardest: random ones of any length, the sums of
// random leaves' edges (an ulp from the plane two leaves share) and their corners (mesh vertices,
// where several leaves meet), the tetrahedron's corners and the axes.
std::vector<Vec3d> HardDirections(const Planet& planet, int level, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> child(0, 3);
  std::vector<Vec3d> dirs;
  for (int i = 0; i < 40; ++i) {
    const double scale = std::ldexp(1.0, static_cast<int>(rng() % 1200) - 600);
    dirs.push_back({normal(rng) * scale, normal(rng) * scale, normal(rng) * scale});
  }
  for (int i = 0; i < 20; ++i) {
    Path leaf;
    for (int k = 0; k < level; ++k) leaf = leaf.child(static_cast<Child>(child(rng)));
    const NodeCorners corners = ComputeNodeCorners(planet, leaf);
    const Vec3d a = Position(corners.vertex[0]), b = Position(corners.vertex[1]);
    dirs.push_back(a);
    dirs.push_back({a[0] + b[0], a[1] + b[1], a[2] + b[2]});
  }
  for (int corner = 0; corner < 4; ++corner) dirs.push_back(Position(TetrahedronVertex(corner)));
  for (const Vec3d& axis : {Vec3d{1, 0, 0}, Vec3d{0, -1, 0}, Vec3d{0, 0, 1}, Vec3d{1, 1, 1}}) {
    dirs.push_back(axis);
  }
  std::shuffle(dirs.begin(), dirs.end(), rng);
  return dirs;
}

TEST(SurfaceAtBatch, EqualsSurfaceAtBitForBit) {
  const Planet planets[] = {
      *Planet::Create({}),
      *Planet::Create({7, 0.5, 0.3}),
      *Planet::Create({123456789, 0.9, 1.0}),
      *Planet::Create({3, 0.65, 0.1, 12, 0.3}),
  };
  for (const Planet& planet : planets) {
    for (int level : {1, 2, 3, 7, 13, 20, 29, Path::kMaxLevel}) {
      SCOPED_TRACE(testing::Message() << "seed " << planet.params().seed << " level " << level);
      ExpectBatchEqualsSurfaceAt(planet, HardDirections(planet, level, 31 * level + 5), level);
    }
  }
}

TEST(SurfaceAtBatch, EveryBatchSizeAroundTheLaneCountEqualsSurfaceAt) {
  const Planet planet = *Planet::Create({5});
  const std::vector<Vec3d> all = HardDirections(planet, 16, 77);
  for (size_t size : {0, 1, 2, 7, 8, 9, 15, 16, 17, 33}) {
    SCOPED_TRACE(testing::Message() << "size " << size);
    const std::vector<Vec3d> dirs(all.begin(), all.begin() + static_cast<ptrdiff_t>(size));
    ExpectBatchEqualsSurfaceAt(planet, dirs, 16);
  }
}

TEST(SurfaceAtBatch, BadEntriesGetSurfaceAtsStatusAndLeaveTheOthersAlone) {
  const Planet planet = *Planet::Create({});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Vec3d bad[] = {{0, 0, 0}, {nan, 0, 1}, {inf, 0, 0}, {0, -inf, 1}, {-0.0, 0, -0.0}};
  std::vector<Vec3d> dirs = HardDirections(planet, 20, 8);
  // Bad entries first and last, in a row, and one alone in an otherwise good group of lanes;
  // then a group that is all bad.
  for (size_t at : {size_t{0}, size_t{1}, size_t{2}, size_t{12}, dirs.size()}) {
    dirs.insert(dirs.begin() + static_cast<ptrdiff_t>(at), bad[at % 5]);
  }
  for (int i = 0; i < 9; ++i) dirs.push_back(bad[i % 5]);
  const std::vector<StatusOr<SurfacePoint>> batch = SurfaceAtBatch(planet, dirs, 20);
  ASSERT_EQ(batch.size(), dirs.size());
  size_t failed = 0;
  for (size_t i = 0; i < dirs.size(); ++i) {
    const auto alone = SurfaceAt(planet, dirs[i], 20);
    ExpectSameAnswer(batch[i], alone, i);
    if (!batch[i].ok()) {
      ++failed;
      EXPECT_EQ(batch[i].status().code(), StatusCode::kInvalidArgument);
    }
  }
  EXPECT_EQ(failed, 14u);
}

TEST(SurfaceAtBatch, LevelOutOfRangeIsAStatusInEveryEntry) {
  const Planet planet = *Planet::Create({});
  const std::vector<Vec3d> dirs = {{0, 0, 1}, {0, 0, 0}, {1, 2, 3}};
  for (int level : {-1, 0, Path::kMaxLevel + 1}) {
    const auto batch = SurfaceAtBatch(planet, dirs, level);
    ASSERT_EQ(batch.size(), dirs.size());
    for (const auto& entry : batch) {
      ASSERT_FALSE(entry.ok());
      EXPECT_EQ(entry.status().code(), StatusCode::kOutOfRange);
    }
  }
}

}  // namespace
}  // namespace planet::generator
