// Vertices and their canonical keys.
//
// Lattice coordinates
// -------------------
// Every vertex of the subdivided tetrahedron is a fixed point of the flat tetrahedron surface:
// a convex combination of the four tetrahedron vertices a, b, c, d (paper Table 2) with weights
// that are multiples of 2^-(level - 1) and sum to one, at most three of them non-zero (the
// weights of the face, edge or corner the vertex lies on). We store the weights scaled by
// 2^kLatticeBits as integers. A vertex has the same weights whichever face, node or tree computes
// it, so they are the canonical key that makes a vertex's random displacement identical for both
// triangles that share its edge, and for a subtree generated alone or as part of the whole planet.
//
// Heights
// -------
// A vertex's height is its radius minus one (the four tetrahedron vertices have height 0). Its
// morph height is the height it would have without its own displacement: the mean height of the
// two vertices whose edge it divides (0 for the tetrahedron vertices).
#pragma once

#include <array>
#include <cstdint>

#include "planet/generator/path.h"
#include "planet/generator/planet.h"

namespace planet::generator {

// Weights are scaled by 2^kLatticeBits: 30 bits hold every vertex down to level kMaxLevel
// (whose weights are multiples of 2^(kLatticeBits - kMaxLevel + 1)) and fit in 32-bit words.
inline constexpr int kLatticeBits = 30;
inline constexpr uint32_t kLatticeOne = uint32_t{1} << kLatticeBits;

struct LatticePoint {
  std::array<uint32_t, 4> w{};  // weights of tetrahedron vertices a, b, c, d; sum kLatticeOne
  friend bool operator==(const LatticePoint&, const LatticePoint&) = default;
};

// The midpoint of two lattice points. Precondition: the weights are even (true for endpoints of
// an edge of a node at a level below kMaxLevel).
LatticePoint LatticeMidpoint(const LatticePoint& p, const LatticePoint& q);

struct Vertex {
  double x = 0, y = 0, z = 0;  // position; the planet's mean radius is 1
  double height = 0;           // radius - 1
  double morph_height = 0;     // height without this vertex's own displacement
  friend bool operator==(const Vertex&, const Vertex&) = default;
};

// Tetrahedron vertex i (0..3 for a, b, c, d): the positions of paper Table 2 normalised exactly,
// e.g. b = (0, 2*sqrt(2)/3, -1/3) rounded to float64, with height 0.
const Vertex& TetrahedronVertex(int i);
LatticePoint TetrahedronLatticePoint(int i);

// The 64-bit hash of a vertex key (docs/generation.md, "Random values"): a counter-based hash of
// the planet's seed and the four weights.
uint64_t VertexHash(uint64_t seed_key, const LatticePoint& key);
// The hash's top 53 bits as a double in [0, 1).
double UnitInterval(uint64_t hash);

// Paper Algorithms 3 and 4 for one edge: the vertex that divides edge p-q of a node at
// `node_level` (>= 1), whose lattice point is `key`. Symmetric in p and q, bit for bit.
Vertex DisplacedMidpoint(const Planet& planet, int node_level, const Vertex& p, const Vertex& q,
                         const LatticePoint& key);

// The three corners (a, b, c) of a node, found by walking its path from the root: O(level).
// The root's corners are (a, a, a), the net folding onto tetrahedron vertex a.
struct NodeCorners {
  std::array<Vertex, 3> vertex;
  std::array<LatticePoint, 3> key;
};
NodeCorners ComputeNodeCorners(const Planet& planet, Path path);

// One step of that walk: the corners of `child` of the node at `level` (1 <= level < kMaxLevel)
// whose corners are `corners`. O(1): the two or three midpoints the child keeps.
NodeCorners ChildCorners(const Planet& planet, int level, const NodeCorners& corners, Child child);
// The corners of all four children (L, T, C, R), each midpoint computed once.
std::array<NodeCorners, 4> SubdivideCorners(const Planet& planet, int level,
                                            const NodeCorners& corners);

}  // namespace planet::generator
