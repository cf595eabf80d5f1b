// ComputeNodeBounds checked against generated subtrees: every vertex must lie inside every bound,
// and the bounds must still be tight enough to be useful.
#include "planet/generator/bounds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "planet/generator/path.h"
#include "planet/generator/planet.h"
#include "planet/generator/subtree.h"
#include "planet/generator/vertex.h"

namespace planet::generator {
namespace {

using Vec3 = std::array<double, 3>;

Vec3 Sub(const Vec3& p, const Vec3& q) { return {p[0] - q[0], p[1] - q[1], p[2] - q[2]}; }
Vec3 Add(const Vec3& p, const Vec3& q) { return {p[0] + q[0], p[1] + q[1], p[2] + q[2]}; }
Vec3 Scale(const Vec3& p, double s) { return {p[0] * s, p[1] * s, p[2] * s}; }
double Dot(const Vec3& p, const Vec3& q) { return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]; }
double Norm(const Vec3& p) { return std::sqrt(Dot(p, p)); }
Vec3 Position(const Vertex& v) { return {v.x, v.y, v.z}; }

// The closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5), by
// Voronoi regions; also right for the degenerate root triangle (a, a, a).
Vec3 ClosestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = Sub(b, a), ac = Sub(c, a), ap = Sub(p, a);
  const double d1 = Dot(ab, ap), d2 = Dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = Sub(p, b);
  const double d3 = Dot(ab, bp), d4 = Dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return Add(a, Scale(ab, d1 / (d1 - d3)));
  const Vec3 cp = Sub(p, c);
  const double d5 = Dot(ab, cp), d6 = Dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return Add(a, Scale(ac, d2 / (d2 - d6)));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    return Add(b, Scale(Sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6))));
  }
  const double denom = 1 / (va + vb + vc);
  return Add(a, Add(Scale(ab, vb * denom), Scale(ac, vc * denom)));
}

double DistanceToTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  return Norm(Sub(p, ClosestPointOnTriangle(p, a, b, c)));
}

// The tests' own reference for the closest-point routine: a point above the middle of a triangle
// and one beyond a corner.
TEST(NodeBounds, PointTriangleDistanceReference) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  EXPECT_DOUBLE_EQ(DistanceToTriangle({0.25, 0.25, 2}, a, b, c), 2);
  EXPECT_DOUBLE_EQ(DistanceToTriangle({2, 0, 0}, a, b, c), 1);
  EXPECT_DOUBLE_EQ(DistanceToTriangle({1, 1, 0}, a, b, c), std::sqrt(0.5));
  EXPECT_DOUBLE_EQ(DistanceToTriangle({3, 4, 0}, a, a, a), 5);
}

const PlanetParams kParamSets[] = {
    {0, 0.65, 0.1},  // the paper's Fig. 9
    {7, 1.0, 0.1},   // R = 1: the series never shrinks and exceeds 1 at the root
    {3, 0.65, 1.0},  // V = 1: the largest displacements
    {11, 0.9, 0.5},  // rough and high
    {5, 0.3, 0.02},  // smooth: bounds dominated by the sphere's curvature
    // Both at their limits: radii may pass through zero, leaving only the origin sphere. The
    // heights random-walk without settling, so nothing shrinks reliably with level (kLastSet).
    {13, 1.0, 1.0},
};

constexpr size_t kLastSet = std::size(kParamSets) - 1;

std::string Describe(const PlanetParams& p, Path path) {
  return "seed " + std::to_string(p.seed) + " R " + std::to_string(p.roughness) + " V " +
         std::to_string(p.variance) + " path '" + path.ToString() + "'";
}

struct Observed {
  double min_radius = INFINITY, max_radius = 0, sphere = 0, error = 0;
};

// Generates the subtree and checks every vertex against every bound; returns the extremes seen.
Observed CheckSubtree(const Planet& planet, Path path, int depth) {
  const NodeBounds bounds = ComputeNodeBounds(planet, path);
  const StatusOr<Subtree> generated = GenerateSubtree(planet, path, depth);
  EXPECT_TRUE(generated.ok()) << generated.status().ToString();
  if (!generated.ok()) return {};
  const Subtree& mesh = *generated;
  const NodeCorners corners = ComputeNodeCorners(planet, path);
  const Vec3 a = Position(corners.vertex[0]), b = Position(corners.vertex[1]),
             c = Position(corners.vertex[2]);
  Observed seen;
  for (const Vertex& v : mesh.vertices) {
    const Vec3 p = Position(v);
    const double r = Norm(p);
    seen.min_radius = std::min(seen.min_radius, r);
    seen.max_radius = std::max(seen.max_radius, r);
    seen.sphere = std::max(seen.sphere, Norm(Sub(p, bounds.center)));
    seen.error = std::max(seen.error, DistanceToTriangle(p, a, b, c));
  }
  const std::string where = Describe(planet.params(), path) + " depth " + std::to_string(depth);
  EXPECT_LE(bounds.min_radius, seen.min_radius) << where;
  EXPECT_GE(bounds.max_radius, seen.max_radius) << where;
  EXPECT_GE(bounds.radius, seen.sphere) << where;
  EXPECT_GE(bounds.geometric_error, seen.error) << where;
  return seen;
}

std::vector<Path> AllPathsToLevel(int max_level) {
  std::vector<Path> all = {Path()};
  for (size_t i = 0; i < all.size(); ++i) {
    if (all[i].level() == max_level) continue;
    for (int c = 0; c < 4; ++c) all.push_back(all[i].child(static_cast<Child>(c)));
  }
  return all;
}

Path RandomPath(std::mt19937_64& rng, int level) {
  Path path;
  for (int i = 0; i < level; ++i) path = path.child(static_cast<Child>(rng() % 4));
  return path;
}

TEST(NodeBounds, ContainEveryVertexOfTheSubtreesOfAllNodesToLevelThree) {
  for (const PlanetParams& params : kParamSets) {
    const Planet planet = *Planet::Create(params);
    for (Path path : AllPathsToLevel(3)) CheckSubtree(planet, path, path.is_root() ? 8 : 5);
  }
}

TEST(NodeBounds, ContainEveryVertexOfTheSubtreesOfRandomDeepNodes) {
  std::mt19937_64 rng(2013);
  for (const PlanetParams& params : kParamSets) {
    const Planet planet = *Planet::Create(params);
    for (int i = 0; i < 60; ++i) {
      const int level = 10 + static_cast<int>(rng() % 16);  // 10..25
      const int depth = std::min(4 + static_cast<int>(rng() % 3), Path::kMaxLevel - level);
      CheckSubtree(planet, RandomPath(rng, level), depth);
    }
  }
}

TEST(NodeBounds, ContainTheLeavesAtTheDeepestLevel) {
  // Subtrees reaching Path::kMaxLevel exercise the end of the series and the rounding padding.
  std::mt19937_64 rng(30);
  for (const PlanetParams& params : kParamSets) {
    const Planet planet = *Planet::Create(params);
    for (int i = 0; i < 10; ++i) {
      CheckSubtree(planet, RandomPath(rng, Path::kMaxLevel - 6), 6);
      CheckSubtree(planet, RandomPath(rng, Path::kMaxLevel), 0);
    }
  }
}

TEST(NodeBounds, RootIsTheSphereAboutTheOrigin) {
  for (const PlanetParams& params : kParamSets) {
    const Planet planet = *Planet::Create(params);
    const NodeBounds root = ComputeNodeBounds(planet, Path());
    EXPECT_EQ(root.center, (std::array<double, 3>{0, 0, 0}));
    EXPECT_EQ(root.radius, root.max_radius);
    // The root's triangle is the point a = (0, 0, 1); the antipode at max_radius is the worst.
    EXPECT_NEAR(root.geometric_error, root.max_radius + 1, 1e-9);
    // Its series starts at level 1: the tetrahedron vertices b, c, d are not displaced.
    double series = 0;
    for (int k = 1; k < Path::kMaxLevel; ++k) series += planet.delta_height(k) / 2;
    EXPECT_NEAR(root.max_radius, 1 + series, 1e-9) << Describe(params, Path());
    EXPECT_NEAR(root.min_radius, std::max(0.0, 1 - series), 1e-9) << Describe(params, Path());
  }
}

// The radius interval is exactly the corners' range widened by the closed-form series, so the
// bounds are as tight as a bound from the corners alone can be.
TEST(NodeBounds, RadiusIntervalIsTheCornerRangeWidenedByTheGeometricSeries) {
  std::mt19937_64 rng(7);
  const PlanetParams params{};  // R = 0.65: the series has the closed form
  const Planet planet = *Planet::Create(params);
  const double v = params.variance, r = params.roughness;
  for (int i = 0; i < 200; ++i) {
    const int level = 1 + static_cast<int>(rng() % Path::kMaxLevel);
    const Path path = RandomPath(rng, level);
    const NodeCorners corners = ComputeNodeCorners(planet, path);
    double lo = INFINITY, hi = -INFINITY;
    for (const Vertex& c : corners.vertex) {
      lo = std::min(lo, c.height);
      hi = std::max(hi, c.height);
    }
    const double series =
        v * std::pow(r, level) * (1 - std::pow(r, Path::kMaxLevel - level)) / (2 * (1 - r));
    const NodeBounds bounds = ComputeNodeBounds(planet, path);
    EXPECT_NEAR(bounds.min_radius, 1 + lo - series, 1e-11) << path.ToString();
    EXPECT_NEAR(bounds.max_radius, 1 + hi + series, 1e-11) << path.ToString();
  }
}

TEST(NodeBounds, ChildBoundsNestInsideTheParentsAndAreNarrower) {
  std::mt19937_64 rng(11);
  for (const PlanetParams& params : kParamSets) {
    const Planet planet = *Planet::Create(params);
    for (int i = 0; i < 100; ++i) {
      const Path parent = RandomPath(rng, static_cast<int>(rng() % Path::kMaxLevel));
      const NodeBounds outer = ComputeNodeBounds(planet, parent);
      for (int c = 0; c < 4; ++c) {
        const Path child = parent.child(static_cast<Child>(c));
        const NodeBounds inner = ComputeNodeBounds(planet, child);
        const std::string where = Describe(params, child);
        EXPECT_GE(inner.min_radius, outer.min_radius - 1e-11) << where;
        EXPECT_LE(inner.max_radius, outer.max_radius + 1e-11) << where;
        // The root's series starts at level 1 like its children's, whose corners (the
        // tetrahedron's vertices) are undisplaced: the faces have the root's interval.
        if (parent.is_root()) {
          EXPECT_LE(inner.max_radius - inner.min_radius, outer.max_radius - outer.min_radius)
              << where;
          EXPECT_LE(inner.radius, outer.radius) << where;
        } else {
          EXPECT_LT(inner.max_radius - inner.min_radius, outer.max_radius - outer.min_radius)
              << where;
          EXPECT_LT(inner.radius, outer.radius) << where;
        }
      }
    }
  }
}

TEST(NodeBounds, GeometricErrorDecreasesWithLevelOnAverage) {
  for (size_t set = 0; set < kLastSet; ++set) {
    const PlanetParams& params = kParamSets[set];
    const Planet planet = *Planet::Create(params);
    std::mt19937_64 rng(params.seed);
    double previous = INFINITY;
    for (int level = 1; level <= Path::kMaxLevel; ++level) {
      double sum = 0;
      for (int i = 0; i < 100; ++i) {
        sum += ComputeNodeBounds(planet, RandomPath(rng, level)).geometric_error;
      }
      const double mean = sum / 100;
      EXPECT_LT(mean, previous) << Describe(params, Path()) << " level " << level;
      previous = mean;
    }
  }
}

// Tightness. No sphere holds a set in less than half its diameter, so radius / (diameter / 2)
// measures the sphere's slack directly; the geometric error is compared with the largest distance
// seen. Both bounds hold for the worst case of every displacement to level 30, whose radial range
// is about 3 times what a depth-6 subtree reaches (the sum of uniform draws rarely approaches its
// extreme), so factors near 3 are the floor for any bound computed from the corners alone.
TEST(NodeBounds, AreWithinASmallFactorOfTheObservedExtentForDeepNodes) {
  std::mt19937_64 rng(99);
  const Planet planet = *Planet::Create(PlanetParams{});
  double worst_sphere = 0, worst_error = 0, worst_width = 0;
  for (int i = 0; i < 40; ++i) {
    const Path path = RandomPath(rng, 8 + static_cast<int>(rng() % 12));
    const Observed seen = CheckSubtree(planet, path, 5);
    const Subtree mesh = *GenerateSubtree(planet, path, 5);
    double diameter = 0;
    for (const Vertex& p : mesh.vertices) {
      for (const Vertex& q : mesh.vertices) {
        diameter = std::max(diameter, Norm(Sub(Position(p), Position(q))));
      }
    }
    const NodeBounds bounds = ComputeNodeBounds(planet, path);
    worst_sphere = std::max(worst_sphere, bounds.radius / (diameter / 2));
    worst_error = std::max(worst_error, bounds.geometric_error / seen.error);
    worst_width = std::max(
        worst_width, (bounds.max_radius - bounds.min_radius) / (seen.max_radius - seen.min_radius));
  }
  std::printf("bound / observed, worst of 40 nodes: radial range %.2f, sphere %.2f, error %.2f\n",
              worst_width, worst_sphere, worst_error);
  EXPECT_LT(worst_sphere, 1.5 * worst_width);
  EXPECT_LT(worst_error, 2.5 * worst_width);
}

}  // namespace
}  // namespace planet::generator
