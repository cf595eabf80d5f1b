// Direct subtree generation: the mesh of any node's subtree, computed alone in O(level + size),
// bit-identical to the same region of the whole planet.
//
// Layout of a subtree of node P at depth d (n = 2^d)
// -------------------------------------------------
// Vertices (P not the root) form a triangular lattice over P's triangle. Lattice point (r, k),
// 0 <= k <= r <= n, is row r counted from P's corner a, column k counted from the edge a-c:
//
//     position weight  ((n - r) * a + (r - k) * c + k * b) / n,   index  r * (r + 1) / 2 + k
//
// so corner a is vertex 0, corner c is index n(n+1)/2 and corner b the last vertex.
// Triangles are the 4^d leaves (level P.level() + d) in quad-tree order: triangle i is leaf
// P + the base-4 digits of i, most significant first, with L=0, T=1, C=2, R=3 (LeafPath).
// Each triangle lists its corners (a, b, c), counter-clockwise seen from outside.
//
// The root (P = "") is the whole planet: its subtree at depth d (>= 1) is the subtrees of
// L, T, C, R at depth d - 1 in that order, with the vertices the faces share listed once: the
// vertices of L in lattice order, then those of T that L does not have, then C's, then R's.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "planet/generator/path.h"
#include "planet/generator/planet.h"
#include "planet/generator/status.h"
#include "planet/generator/vertex.h"

namespace planet::generator {

// The deepest subtree generated in one call: 4^12 = 16.8 M triangles, exactly the paper's Fig. 9
// planet ("11 levels of subdivision" below the faces: the root at depth 12, about 0.55 GB).
// Deeper levels are reached by deeper paths.
inline constexpr int kMaxSubtreeDepth = 12;

using Triangle = std::array<uint32_t, 3>;

struct Subtree {
  Path path;
  int depth = 0;
  std::vector<Vertex> vertices;
  std::vector<Triangle> triangles;
};

// 4^depth.
size_t SubtreeTriangleCount(int depth);
// (2^d + 1)(2^d + 2) / 2 for a node, 4^d / 2 + 2 for the root.
size_t SubtreeVertexCount(Path path, int depth);
// The index of lattice point (r, k) in a non-root subtree.
inline size_t LatticeIndex(uint32_t r, uint32_t k) { return size_t{r} * (r + 1) / 2 + k; }

// Checks that (path, depth) names a subtree: 0 <= depth <= kMaxSubtreeDepth,
// path.level() + depth <= Path::kMaxLevel, and depth >= 1 for the root.
Status ValidateSubtree(Path path, int depth);

// Generates the subtree of `path` at `depth`; an error status for an invalid (path, depth).
StatusOr<Subtree> GenerateSubtree(const Planet& planet, Path path, int depth);

// The leaf path of triangle `index` of the subtree of (path, depth).
// Precondition: index < SubtreeTriangleCount(depth).
Path LeafPath(Path path, int depth, size_t index);

// The triangles of a non-root subtree at `depth` depend on nothing but the depth; shared and
// cached for small depths. Precondition: 0 <= depth <= kMaxSubtreeDepth.
std::vector<Triangle> LatticeTriangles(int depth);

}  // namespace planet::generator
