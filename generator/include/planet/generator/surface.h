// Height and ray queries against the served surface: the triangle mesh of one leaf level, the
// very piecewise-linear surface that a tile whose leaves are at that level draws. Nothing is
// generated but the nodes on the way down: O(level) for SurfaceAt, O(level x candidates) for
// Raycast, each vertex bit-identical to the tiles' (the same corners walk, vertex.h).
//
// Exactness
// ---------
// Every query decides "does the ray meet leaf (a, b, c)" with one test, IntersectTriangle: the
// signs of the three edge functions  w_a = d·(B × C), w_b = d·(C × A), w_c = d·(A × B)  with
// A = a - o, ... (each computed as d·(P × (Q - P)) from the edge's lexicographically smaller end,
// which is accurate for tiny leaves). A neighbour evaluates a shared edge with its endpoints
// swapped and gets the exact negation, so the test is watertight: a ray never slips between two
// leaves, and one through an edge meets both. SurfaceAt returns a leaf that this test accepts
// (and so does the tile containing it), Raycast the nearest accepted leaf; the point is the one
// IntersectTriangle computes from the leaf's corners. So the answers equal intersecting the mesh
// of any tile that contains the leaf, bit for bit. (For a direction exactly along a mesh vertex
// rounding can make all its leaves reject it by an ulp; SurfaceAt then returns the least
// rejecting one, whose point is the vertex to rounding.)
#pragma once

#include <array>
#include <optional>
#include <span>
#include <vector>

#include "planet/generator/path.h"
#include "planet/generator/planet.h"
#include "planet/generator/status.h"

namespace planet::generator {

using Vec3d = std::array<double, 3>;

struct SurfacePoint {
  Vec3d point{};      // where the ray meets the leaf's flat triangle
  double height = 0;  // |point| - 1
  Vec3d normal{};     // the leaf's unit face normal, (b - a) × (c - a) normalised: outwards
  Path leaf;          // the leaf (of exactly the level asked for) whose triangle holds the point
};

struct RayHit {
  Vec3d point{};
  double distance = 0;  // from the origin along the unit direction
  double height = 0;    // |point| - 1
  Vec3d normal{};       // the leaf's face normal (outwards, whichever side the ray came from)
  Path leaf;
};

// Where the ray from the planet's centre along `direction` (any length, non-zero, finite) meets
// the mesh of `leaf_level` (1 = the tetrahedron's faces .. Path::kMaxLevel). The mesh is star-
// shaped from the centre (every leaf's directions are a cone, and the cones tile space), so there
// is exactly one such point. Errors: invalid_argument for a zero or non-finite direction,
// out_of_range for the level. O(leaf_level).
StatusOr<SurfacePoint> SurfaceAt(const Planet& planet, const Vec3d& direction, int leaf_level);

// SurfaceAt for many directions: entry i is SurfaceAt(planet, directions[i], leaf_level), bit
// for bit, status included (invalid_argument for that entry's zero or non-finite direction;
// out_of_range in every entry for the level). The descents of 8 directions are walked together,
// one level at a time, so that their dependency chains overlap: about 1.3× the throughput of
// calling SurfaceAt for each (docs/benchmarks.md, "Queries"). O(directions × leaf_level).
std::vector<StatusOr<SurfacePoint>> SurfaceAtBatch(const Planet& planet,
                                                   std::span<const Vec3d> directions,
                                                   int leaf_level);

// The first point where the ray origin + t·d̂ (t in [0, max_distance], d̂ = direction / |direction|)
// meets the mesh of `leaf_level`, from either side; nullopt if it misses. Walks the quad-tree from
// the faces best-first, pruning every node whose analytic bounds (bounds.h: the radius shell and
// the cone of its corners' directions) the ray does not enter before the best hit so far.
// Errors: invalid_argument for a non-finite origin, a zero or non-finite direction, a NaN or
// negative max_distance (+infinity is allowed); out_of_range for the level.
StatusOr<std::optional<RayHit>> Raycast(const Planet& planet, const Vec3d& origin,
                                        const Vec3d& direction, int leaf_level,
                                        double max_distance);

// The watertight ray-triangle test every query uses (see "Exactness"). The ray is origin + t·d
// (d need not be unit; t is in units of |d|); the triangle (a, b, c) is hit from either side if
// the three edge functions have one sign (zeros allowed) and the ray is not parallel to it. t is
// where the ray meets the corners' plane, N·(p - o) / N·d with N = (b - a) × (c - a) and p the
// corner of largest |weight| (so a ray through a corner meets it exactly).
struct TriangleIntersection {
  bool hit = false;
  double t = 0;               // the ray parameter of the hit
  Vec3d point{};              // origin + t·d
  std::array<double, 3> w{};  // the edge functions (unnormalised barycentric weights of a, b, c)
};
TriangleIntersection IntersectTriangle(const Vec3d& origin, const Vec3d& d, const Vec3d& a,
                                       const Vec3d& b, const Vec3d& c);

}  // namespace planet::generator
