// Vertex keys, the tetrahedron of paper Table 2, and the walk from the root to a node's corners.
#include "planet/generator/vertex.h"

#include <cassert>

#include "displacement_inl.h"

namespace planet::generator {
namespace {

// Paper Table 2, normalised exactly: a = (0, 0, 1), b = (0, 2√2/3, -1/3),
// c = (√6/3, -√2/3, -1/3), d = (-√6/3, -√2/3, -1/3), each coordinate the float64 nearest the
// exact value (the paper prints them to six digits). tests/generator/vertex_test.cc checks the
// literals against sqrt.
constexpr double kTwoRootTwoThirds = 0x1.e2b7dddfefa67p-1;  // 0.9428090415820635
constexpr double kRootSixThirds = 0x1.a20bd700c2c3dp-1;     // 0.8164965809277259
constexpr double kRootTwoThirds = 0x1.e2b7dddfefa67p-2;     // 0.47140452079103173
constexpr double kOneThird = 0x1.5555555555555p-2;          // 0.3333333333333333

const Vertex kTetrahedron[4] = {
    {0.0, 0.0, 1.0, 0.0, 0.0},
    {0.0, kTwoRootTwoThirds, -kOneThird, 0.0, 0.0},
    {kRootSixThirds, -kRootTwoThirds, -kOneThird, 0.0, 0.0},
    {-kRootSixThirds, -kRootTwoThirds, -kOneThird, 0.0, 0.0},
};

// Paper Table 1 / Algorithm 1: the corners (a, b, c) of the root's children L, T, C, R as
// tetrahedron vertex indices.
constexpr int kFaceCorners[4][3] = {
    {2, 1, 0},  // L = (c, b, a)
    {0, 3, 2},  // T = (a, d, c)
    {1, 2, 3},  // C = (b, c, d)
    {3, 0, 1},  // R = (d, a, b)
};

}  // namespace

LatticePoint LatticeMidpoint(const LatticePoint& p, const LatticePoint& q) {
  LatticePoint m;
  for (int i = 0; i < 4; ++i) {
    assert((p.w[i] & 1) == 0 && (q.w[i] & 1) == 0);
    m.w[i] = p.w[i] / 2 + q.w[i] / 2;
  }
  return m;
}

const Vertex& TetrahedronVertex(int i) {
  assert(i >= 0 && i < 4);
  return kTetrahedron[i];
}

LatticePoint TetrahedronLatticePoint(int i) {
  assert(i >= 0 && i < 4);
  LatticePoint p;
  p.w[i] = kLatticeOne;
  return p;
}

uint64_t VertexHash(uint64_t seed_key, const LatticePoint& key) {
  return internal::HashKeyWords(seed_key, internal::PackWeights(key.w[0], key.w[1]),
                                internal::PackWeights(key.w[2], key.w[3]));
}

double UnitInterval(uint64_t hash) { return internal::ToUnitInterval(hash); }

Vertex DisplacedMidpoint(const Planet& planet, int node_level, const Vertex& p, const Vertex& q,
                         const LatticePoint& key) {
  assert(node_level >= 1 && node_level < Path::kMaxLevel);
  Vertex out;
  internal::DisplaceMidpoint(planet.delta_height(node_level), VertexHash(planet.seed_key(), key), p,
                             q, out);
  return out;
}

namespace {

// The vertex that divides edge i-j of a node at `level`, with its key.
void CornerMidpoint(const Planet& planet, int level, const NodeCorners& corners, int i, int j,
                    Vertex& vertex, LatticePoint& key) {
  key = LatticeMidpoint(corners.key[i], corners.key[j]);
  vertex = DisplacedMidpoint(planet, level, corners.vertex[i], corners.vertex[j], key);
}

}  // namespace

NodeCorners ChildCorners(const Planet& planet, int level, const NodeCorners& corners, Child child) {
  NodeCorners next;
  auto& nv = next.vertex;
  auto& nk = next.key;
  constexpr int a = 0, b = 1, c = 2;
  auto midpoint = [&](int i, int j, int slot) {
    CornerMidpoint(planet, level, corners, i, j, nv[slot], nk[slot]);
  };
  auto keep = [&](int i, int slot) {
    nv[slot] = corners.vertex[i];
    nk[slot] = corners.key[i];
  };
  switch (child) {
    case Child::kLeft:  // (ca, bc, c)
      midpoint(c, a, 0), midpoint(b, c, 1), keep(c, 2);
      break;
    case Child::kTop:  // (a, ab, ca)
      keep(a, 0), midpoint(a, b, 1), midpoint(c, a, 2);
      break;
    case Child::kCentre:  // (bc, ca, ab)
      midpoint(b, c, 0), midpoint(c, a, 1), midpoint(a, b, 2);
      break;
    case Child::kRight:  // (ab, b, bc)
      midpoint(a, b, 0), keep(b, 1), midpoint(b, c, 2);
      break;
  }
  return next;
}

std::array<NodeCorners, 4> SubdivideCorners(const Planet& planet, int level,
                                            const NodeCorners& corners) {
  constexpr int a = 0, b = 1, c = 2;
  Vertex ab, bc, ca;
  LatticePoint kab, kbc, kca;
  CornerMidpoint(planet, level, corners, a, b, ab, kab);
  CornerMidpoint(planet, level, corners, b, c, bc, kbc);
  CornerMidpoint(planet, level, corners, c, a, ca, kca);
  const auto& v = corners.vertex;
  const auto& k = corners.key;
  return {{
      {{ca, bc, v[c]}, {kca, kbc, k[c]}},  // L
      {{v[a], ab, ca}, {k[a], kab, kca}},  // T
      {{bc, ca, ab}, {kbc, kca, kab}},     // C
      {{ab, v[b], bc}, {kab, k[b], kbc}},  // R
  }};
}

NodeCorners ComputeNodeCorners(const Planet& planet, Path path) {
  NodeCorners corners;
  if (path.is_root()) {
    for (int i = 0; i < 3; ++i) {
      corners.vertex[i] = kTetrahedron[0];
      corners.key[i] = TetrahedronLatticePoint(0);
    }
    return corners;
  }
  const int face = static_cast<int>(path.child_at(0));
  for (int i = 0; i < 3; ++i) {
    corners.vertex[i] = kTetrahedron[kFaceCorners[face][i]];
    corners.key[i] = TetrahedronLatticePoint(kFaceCorners[face][i]);
  }
  // Descend: at each level compute only the midpoints the child keeps (Algorithm 3's child
  // constructors), each exactly as the whole-tree subdivision would.
  for (int level = 1; level < path.level(); ++level) {
    corners = ChildCorners(planet, level, corners, path.child_at(level));
  }
  return corners;
}

}  // namespace planet::generator
