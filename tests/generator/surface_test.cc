// SurfaceAt and Raycast against brute force over generated meshes: the whole planet at shallow
// levels, and the tile that contains the answer at deep ones. The answer must be a leaf the
// watertight test accepts (the only one, off edges), with the point the tile's own triangle gives.
#include "planet/generator/surface.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "planet/generator/subtree.h"
#include "planet/generator/vertex.h"

namespace planet::generator {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Planet MakePlanet(uint64_t seed = 0, double roughness = 0.65, double variance = 0.1) {
  return *Planet::Create({seed, roughness, variance});
}

Vec3d Position(const Vertex& v) { return {v.x, v.y, v.z}; }
double Norm(const Vec3d& p) { return std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]); }
Vec3d Unit(const Vec3d& p) {
  const double n = Norm(p);
  return {p[0] / n, p[1] / n, p[2] / n};
}
Vec3d Add(const Vec3d& p, const Vec3d& q) { return {p[0] + q[0], p[1] + q[1], p[2] + q[2]}; }
Vec3d Scale(const Vec3d& p, double s) { return {p[0] * s, p[1] * s, p[2] * s}; }

Vec3d RandomDirection(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  return Unit({normal(rng), normal(rng), normal(rng)});
}

// A mesh triangle with its leaf path.
struct MeshLeaf {
  Path path;
  Vec3d a, b, c;
};

std::vector<MeshLeaf> Leaves(const Subtree& mesh) {
  std::vector<MeshLeaf> out;
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Triangle& t = mesh.triangles[i];
    out.push_back({LeafPath(mesh.path, mesh.depth, i), Position(mesh.vertices[t[0]]),
                   Position(mesh.vertices[t[1]]), Position(mesh.vertices[t[2]])});
  }
  return out;
}

// The leaves of `mesh` the ray from the centre along unit u meets (front side: all weights >= 0).
std::vector<const MeshLeaf*> RadialHits(const std::vector<MeshLeaf>& leaves, const Vec3d& u) {
  std::vector<const MeshLeaf*> hits;
  for (const MeshLeaf& leaf : leaves) {
    const TriangleIntersection x = IntersectTriangle({0, 0, 0}, u, leaf.a, leaf.b, leaf.c);
    if (x.hit && x.w[0] >= 0 && x.w[1] >= 0 && x.w[2] >= 0) hits.push_back(&leaf);
  }
  return hits;
}

const MeshLeaf* Find(const std::vector<const MeshLeaf*>& hits, Path path) {
  for (const MeshLeaf* leaf : hits) {
    if (leaf->path == path) return leaf;
  }
  return nullptr;
}

// The point, height and normal SurfaceAt must give for `leaf`: its triangle intersected as-is.
void ExpectAnswerOfLeaf(const SurfacePoint& s, const MeshLeaf& leaf, const Vec3d& u) {
  const TriangleIntersection x = IntersectTriangle({0, 0, 0}, u, leaf.a, leaf.b, leaf.c);
  EXPECT_EQ(s.point, x.point);
  EXPECT_EQ(s.height, Norm(x.point) - 1);
  const Vec3d e1 = {leaf.b[0] - leaf.a[0], leaf.b[1] - leaf.a[1], leaf.b[2] - leaf.a[2]};
  const Vec3d e2 = {leaf.c[0] - leaf.a[0], leaf.c[1] - leaf.a[1], leaf.c[2] - leaf.a[2]};
  const Vec3d n = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                   e1[0] * e2[1] - e1[1] * e2[0]};
  const Vec3d unit_n = Scale(n, 1 / Norm(n));
  EXPECT_EQ(s.normal, unit_n);
  EXPECT_GT(s.normal[0] * u[0] + s.normal[1] * u[1] + s.normal[2] * u[2], 0) << "faces outwards";
}

TEST(SurfaceAt, EqualsIntersectingTheWholePlanetMeshForRandomDirections) {
  for (int level = 1; level <= 6; ++level) {
    const Planet planet = MakePlanet(7);
    const std::vector<MeshLeaf> leaves = Leaves(*GenerateSubtree(planet, Path(), level));
    std::mt19937_64 rng(level);
    for (int i = 0; i < 200; ++i) {
      const Vec3d u = RandomDirection(rng);
      auto s = SurfaceAt(planet, u, level);
      ASSERT_TRUE(s.ok()) << s.status().ToString();
      EXPECT_EQ(s->leaf.level(), level);
      const auto hits = RadialHits(leaves, u);
      ASSERT_EQ(hits.size(), 1u) << "level " << level << ": a random direction meets one leaf";
      EXPECT_EQ(s->leaf, hits[0]->path);
      ExpectAnswerOfLeaf(*s, *hits[0], u);
    }
  }
}

TEST(SurfaceAt, EqualsIntersectingTheTileThatContainsItAtDeepLevels) {
  const Planet planet = MakePlanet(3);
  for (int level : {12, 20, 30}) {
    std::mt19937_64 rng(level);
    for (int i = 0; i < 12; ++i) {
      const Vec3d u = RandomDirection(rng);
      auto s = SurfaceAt(planet, u, level);
      ASSERT_TRUE(s.ok());
      ASSERT_EQ(s->leaf.level(), level);
      const Path tile = s->leaf.ancestor(level - 5);
      const auto leaves = Leaves(*GenerateSubtree(planet, tile, 5));
      const auto hits = RadialHits(leaves, u);
      ASSERT_EQ(hits.size(), 1u) << "level " << level;
      EXPECT_EQ(s->leaf, hits[0]->path);
      ExpectAnswerOfLeaf(*s, *hits[0], u);
    }
  }
}

TEST(SurfaceAt, DirectionsOnMeshEdgesGetALeafThatAcceptsThem) {
  // Along the sum of an edge's endpoints: within an ulp of the plane the two leaves share.
  const Planet planet = MakePlanet(11);
  for (int level : {2, 5, 7}) {
    const Subtree mesh = *GenerateSubtree(planet, Path(), level);
    const std::vector<MeshLeaf> leaves = Leaves(mesh);
    std::mt19937_64 rng(100 + level);
    std::uniform_int_distribution<size_t> pick(0, mesh.triangles.size() - 1);
    for (int i = 0; i < 100; ++i) {
      const MeshLeaf& leaf = leaves[pick(rng)];
      const Vec3d ends[3][2] = {{leaf.a, leaf.b}, {leaf.b, leaf.c}, {leaf.c, leaf.a}};
      const auto& edge = ends[i % 3];
      const Vec3d u = Unit(Add(edge[0], edge[1]));
      auto s = SurfaceAt(planet, u, level);
      ASSERT_TRUE(s.ok());
      const auto hits = RadialHits(leaves, u);
      ASSERT_GE(hits.size(), 1u) << "watertight: an edge direction meets a leaf";
      ASSERT_LE(hits.size(), 2u);
      const MeshLeaf* found = Find(hits, s->leaf);
      ASSERT_NE(found, nullptr) << "level " << level << " leaf " << s->leaf.ToString();
      ExpectAnswerOfLeaf(*s, *found, u);
    }
  }
}

TEST(SurfaceAt, DirectionsOfMeshVerticesMeetTheVertex) {
  const Planet planet = MakePlanet(5);
  for (int level : {3, 6}) {
    const Subtree mesh = *GenerateSubtree(planet, Path(), level);
    const std::vector<MeshLeaf> leaves = Leaves(mesh);
    for (size_t i = 0; i < mesh.vertices.size(); i += 7) {
      const Vertex& v = mesh.vertices[i];
      const Vec3d p = Position(v);
      auto s = SurfaceAt(planet, p, level);
      ASSERT_TRUE(s.ok());
      EXPECT_EQ(s->point, p) << "vertex " << i;
      EXPECT_NEAR(s->height, v.height, 1e-15);
      const auto hits = RadialHits(leaves, p);
      if (!hits.empty()) {
        EXPECT_NE(Find(hits, s->leaf), nullptr) << "vertex " << i;
      }
      // The leaf has the vertex as a corner.
      const auto own = Leaves(*GenerateSubtree(planet, s->leaf, 0));
      const bool has_corner = own[0].a == p || own[0].b == p || own[0].c == p;
      EXPECT_TRUE(has_corner) << "vertex " << i << " leaf " << s->leaf.ToString();
    }
  }
}

TEST(SurfaceAt, TetrahedronCornersMeetTheUndisplacedCornerAtEveryLevel) {
  const Planet planet = MakePlanet(0);
  for (int corner = 0; corner < 4; ++corner) {
    const Vertex& t = TetrahedronVertex(corner);
    const Vec3d p = Position(t);
    for (int level = 1; level <= Path::kMaxLevel; ++level) {
      auto s = SurfaceAt(planet, p, level);
      ASSERT_TRUE(s.ok());
      EXPECT_EQ(s->point, p) << "corner " << corner << " level " << level;
      EXPECT_NEAR(s->height, 0.0, 1e-15) << "corner " << corner << " level " << level;
      EXPECT_EQ(s->leaf.level(), level);
    }
    // Against the whole planet: one of the three leaves at the corner.
    const auto leaves = Leaves(*GenerateSubtree(planet, Path(), 4));
    auto s = SurfaceAt(planet, p, 4);
    const auto hits = RadialHits(leaves, p);
    EXPECT_LE(hits.size(), 3u);
    if (!hits.empty()) {
      EXPECT_NE(Find(hits, s->leaf), nullptr);
    }
  }
}

TEST(SurfaceAt, DoesNotDependOnTheDirectionsLength) {
  const Planet planet = MakePlanet(2);
  std::mt19937_64 rng(9);
  for (int i = 0; i < 50; ++i) {
    const Vec3d u = RandomDirection(rng);
    auto unit = SurfaceAt(planet, u, 16);
    for (double scale : {1e-300, 1e-5, 3.0, 1e300}) {
      auto scaled = SurfaceAt(planet, Scale(u, scale), 16);
      ASSERT_TRUE(scaled.ok());
      EXPECT_EQ(scaled->leaf, unit->leaf);
      EXPECT_NEAR(scaled->height, unit->height, 1e-15);
    }
  }
}

TEST(SurfaceAt, BadInputIsAStatus) {
  const Planet planet = MakePlanet();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Vec3d& d : {Vec3d{0, 0, 0}, Vec3d{nan, 0, 1}, Vec3d{kInf, 0, 0}, Vec3d{0, -kInf, 1}}) {
    auto s = SurfaceAt(planet, d, 10);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument);
  }
  for (int level : {-1, 0, Path::kMaxLevel + 1, 1000}) {
    auto s = SurfaceAt(planet, {0, 0, 1}, level);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.status().code(), StatusCode::kOutOfRange);
  }
}

// The nearest hit of the ray among `leaves` (either side), by the same test.
std::optional<double> BruteForceRay(const std::vector<MeshLeaf>& leaves, const Vec3d& o,
                                    const Vec3d& d, double max_distance, Path* leaf = nullptr) {
  std::optional<double> best;
  for (const MeshLeaf& l : leaves) {
    const TriangleIntersection x = IntersectTriangle(o, d, l.a, l.b, l.c);
    if (x.hit && x.t >= 0 && x.t <= max_distance && (!best || x.t < *best)) {
      best = x.t;
      if (leaf) *leaf = l.path;
    }
  }
  return best;
}

TEST(Raycast, EqualsTheNearestHitOfTheWholePlanetMesh) {
  for (int level : {1, 3, 5}) {
    const Planet planet = MakePlanet(4, 0.8, 0.2);  // rough: many near misses and re-entries
    const std::vector<MeshLeaf> leaves = Leaves(*GenerateSubtree(planet, Path(), level));
    std::mt19937_64 rng(level);
    std::uniform_real_distribution<double> radius(0.7, 3.0), spread(0.0, 1.2);
    int hits = 0, misses = 0;
    for (int i = 0; i < 150; ++i) {
      const Vec3d o = Scale(RandomDirection(rng), radius(rng));
      const Vec3d target = Scale(RandomDirection(rng), spread(rng));
      const Vec3d d = Unit({target[0] - o[0], target[1] - o[1], target[2] - o[2]});
      const double max_distance = i % 5 == 0 ? 1.5 : kInf;
      auto hit = Raycast(planet, o, d, level, max_distance);
      ASSERT_TRUE(hit.ok()) << hit.status().ToString();
      Path expected_leaf;
      const auto expected = BruteForceRay(leaves, o, d, max_distance, &expected_leaf);
      ASSERT_EQ(hit->has_value(), expected.has_value()) << "ray " << i << " level " << level;
      if (!expected) {
        ++misses;
        continue;
      }
      ++hits;
      const RayHit& h = **hit;
      EXPECT_EQ(h.leaf.level(), level);
      if (h.leaf == expected_leaf) {
        EXPECT_EQ(h.distance, *expected * Norm(d));
      } else {
        EXPECT_NEAR(h.distance, *expected, 1e-12) << "a tie on a shared edge";
      }
      EXPECT_NEAR(Norm(h.point) - 1, h.height, 1e-15);
    }
    EXPECT_GT(hits, 20);
    EXPECT_GT(misses, 5);
  }
}

TEST(Raycast, DownwardRayMeetsTheSurfaceAtPoint) {
  const Planet planet = MakePlanet(1);
  std::mt19937_64 rng(77);
  for (int level : {8, 20}) {
    for (int i = 0; i < 10; ++i) {
      const Vec3d u = RandomDirection(rng);
      auto s = SurfaceAt(planet, u, level);
      auto hit = Raycast(planet, Scale(u, 2.0), Scale(u, -1.0), level, kInf);
      ASSERT_TRUE(hit.ok());
      ASSERT_TRUE(hit->has_value());
      EXPECT_EQ((*hit)->leaf, s->leaf);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR((*hit)->point[k], s->point[k], 1e-13);
      EXPECT_NEAR((*hit)->distance, 2.0 - Norm(s->point), 1e-13);
      EXPECT_EQ((*hit)->normal, s->normal);
    }
  }
}

TEST(Raycast, EqualsIntersectingTheTileThatContainsItAtLevel20) {
  const Planet planet = MakePlanet(6);
  std::mt19937_64 rng(5);
  for (int i = 0; i < 6; ++i) {
    const Vec3d u = RandomDirection(rng);
    // A slanted ray from 1.01 planet radii towards the ground below it.
    const Vec3d o = Scale(u, 1.01);
    const Vec3d side = Unit({u[1], -u[0], 0.3});
    const Vec3d d = Unit(Add(Scale(u, -1.0), Scale(side, 0.5)));
    auto hit = Raycast(planet, o, d, 20, kInf);
    ASSERT_TRUE(hit.ok());
    ASSERT_TRUE(hit->has_value());
    const Path tile = (*hit)->leaf.ancestor(15);
    const auto leaves = Leaves(*GenerateSubtree(planet, tile, 5));
    const auto expected = BruteForceRay(leaves, o, d, kInf);
    ASSERT_TRUE(expected.has_value());
    EXPECT_EQ((*hit)->distance, *expected * Norm(d));
  }
}

TEST(Raycast, MaxDistanceAndDirectionDecideMisses) {
  const Planet planet = MakePlanet();
  const Vec3d o = {0, 0, 3};
  auto down = Raycast(planet, o, {0, 0, -1}, 10, kInf);
  ASSERT_TRUE(down.ok() && down->has_value());
  const double distance = (*down)->distance;
  auto short_ray = Raycast(planet, o, {0, 0, -1}, 10, distance * (1 - 1e-9));
  ASSERT_TRUE(short_ray.ok());
  EXPECT_FALSE(short_ray->has_value());
  auto exact = Raycast(planet, o, {0, 0, -1}, 10, distance);
  ASSERT_TRUE(exact.ok());
  EXPECT_TRUE(exact->has_value());
  auto away = Raycast(planet, o, {0, 0, 1}, 10, kInf);
  ASSERT_TRUE(away.ok());
  EXPECT_FALSE(away->has_value());
  auto past = Raycast(planet, o, {1, 0, 0}, 10, kInf);  // passes 3 radii from the centre
  ASSERT_TRUE(past.ok());
  EXPECT_FALSE(past->has_value());
}

TEST(Raycast, BadInputIsAStatus) {
  const Planet planet = MakePlanet();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto code = [&](const Vec3d& o, const Vec3d& d, int level, double max) {
    auto hit = Raycast(planet, o, d, level, max);
    return hit.ok() ? StatusCode::kOk : hit.status().code();
  };
  EXPECT_EQ(code({0, 0, 2}, {0, 0, 0}, 5, kInf), StatusCode::kInvalidArgument);
  EXPECT_EQ(code({nan, 0, 2}, {0, 0, -1}, 5, kInf), StatusCode::kInvalidArgument);
  EXPECT_EQ(code({0, 0, kInf}, {0, 0, -1}, 5, kInf), StatusCode::kInvalidArgument);
  EXPECT_EQ(code({0, 0, 2}, {0, nan, -1}, 5, kInf), StatusCode::kInvalidArgument);
  EXPECT_EQ(code({0, 0, 2}, {0, 0, -1}, 5, -1), StatusCode::kInvalidArgument);
  EXPECT_EQ(code({0, 0, 2}, {0, 0, -1}, 5, nan), StatusCode::kInvalidArgument);
  EXPECT_EQ(code({0, 0, 2}, {0, 0, -1}, 0, kInf), StatusCode::kOutOfRange);
  EXPECT_EQ(code({0, 0, 2}, {0, 0, -1}, 31, kInf), StatusCode::kOutOfRange);
  EXPECT_EQ(code({0, 0, 2}, {0, 0, -1}, 5, 0), StatusCode::kOk);
}

TEST(IntersectTriangle, AgreesWithMollerTrumboreAndIsWatertightAcrossAnEdge) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> coord(-1, 1);
  for (int i = 0; i < 1000; ++i) {
    const Vec3d a = {coord(rng), coord(rng), coord(rng)}, b = {coord(rng), coord(rng), coord(rng)},
                c = {coord(rng), coord(rng), coord(rng)}, e = {coord(rng), coord(rng), coord(rng)};
    const Vec3d o = {coord(rng) * 3, coord(rng) * 3, 3};
    // Only a consistently wound pair (e across the edge from a, as seen from o) is a surface.
    const auto volume = [&](const Vec3d& p, const Vec3d& q, const Vec3d& r) {
      const Vec3d P = {p[0] - o[0], p[1] - o[1], p[2] - o[2]};
      const Vec3d Q = {q[0] - o[0], q[1] - o[1], q[2] - o[2]};
      const Vec3d R = {r[0] - o[0], r[1] - o[1], r[2] - o[2]};
      return P[0] * (Q[1] * R[2] - Q[2] * R[1]) - P[1] * (Q[0] * R[2] - Q[2] * R[0]) +
             P[2] * (Q[0] * R[1] - Q[1] * R[0]);
    };
    if ((volume(a, b, c) > 0) != (volume(e, c, b) > 0)) continue;
    // Through a random point of edge b-c shared by (a, b, c) and (e, c, b).
    std::uniform_real_distribution<double> f(0, 1);
    const double s = f(rng);
    const Vec3d on_edge = Add(Scale(b, s), Scale(c, 1 - s));
    const Vec3d d = {on_edge[0] - o[0], on_edge[1] - o[1], on_edge[2] - o[2]};
    const TriangleIntersection x = IntersectTriangle(o, d, a, b, c);
    const TriangleIntersection y = IntersectTriangle(o, d, e, c, b);
    EXPECT_TRUE(x.hit || y.hit) << "no ray slips through a shared edge";
    EXPECT_EQ(x.w[0], -y.w[0]) << "the shared edge's function is negated exactly";
    // Against Moller-Trumbore's t.
    const Vec3d e1 = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const Vec3d e2 = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const Vec3d pv = {d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2],
                      d[0] * e2[1] - d[1] * e2[0]};
    const double det = e1[0] * pv[0] + e1[1] * pv[1] + e1[2] * pv[2];
    const Vec3d tv = {o[0] - a[0], o[1] - a[1], o[2] - a[2]};
    const Vec3d qv = {tv[1] * e1[2] - tv[2] * e1[1], tv[2] * e1[0] - tv[0] * e1[2],
                      tv[0] * e1[1] - tv[1] * e1[0]};
    if (std::abs(det) > 1e-6) {
      EXPECT_NEAR(x.t, (e2[0] * qv[0] + e2[1] * qv[1] + e2[2] * qv[2]) / det, 1e-9);
    }
    if (x.hit) {
      EXPECT_NEAR(x.t, 1.0, 1e-9);
    }
  }
  // A plain hit: the unit triangle in z = 0 from above.
  const TriangleIntersection x =
      IntersectTriangle({0.25, 0.25, 2}, {0, 0, -1}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  EXPECT_TRUE(x.hit);
  EXPECT_EQ(x.t, 2.0);
  EXPECT_EQ(x.point, (Vec3d{0.25, 0.25, 0}));
  EXPECT_FALSE(IntersectTriangle({2, 2, 2}, {0, 0, -1}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}).hit);
  EXPECT_FALSE(IntersectTriangle({0.2, 0.2, 2}, {1, 0, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}).hit);
}

}  // namespace
}  // namespace planet::generator
