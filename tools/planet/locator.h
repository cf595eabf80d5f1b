// Point location on a whole-planet mesh: which leaf triangle a direction from the centre hits.
//
// The mesh of GenerateSubtree(planet, Path(), level) lists its triangles in quad-tree order, so
// node j of level l (its digits read as a base-4 number) owns the leaves [j * 4^m, (j + 1) * 4^m),
// m = level - l, and its corners can be read off three of them: a is corner a of leaf
// P + TTT..., b is corner b of P + RRR... and c is corner c of P + LLL.... No tree is stored.
//
// Every vertex lies along the sum of its edge's endpoints, so a node's four children tile its
// spherical triangle exactly (up to rounding); one descent with great-circle sign tests per
// level finds the leaf in O(level).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "planet/generator/subtree.h"
#include "vec3.h"

namespace planet::tools {

struct LeafHit {
  size_t triangle = 0;             // index into mesh.triangles
  std::array<double, 3> weight{};  // barycentric weights of corners (a, b, c), summing to 1
};

class PlanetLocator {
 public:
  // Precondition: `mesh` is a whole planet (path root, depth >= 1) and outlives the locator.
  explicit PlanetLocator(const generator::Subtree& mesh);

  // The leaf triangle whose spherical triangle contains `direction` (any length > 0), and the
  // weights that interpolate its corners at the point where the ray meets the flat triangle.
  LeafHit Locate(Vec3 direction) const;

  int depth() const { return depth_; }

 private:
  // Mesh positions of corner a, b or c of node `index` at `level` (1 <= level <= depth_).
  Vec3 CornerA(int level, size_t index) const;
  Vec3 CornerB(int level, size_t index) const;
  Vec3 CornerC(int level, size_t index) const;
  Vec3 At(uint32_t vertex) const { return Position(mesh_.vertices[vertex]); }

  const generator::Subtree& mesh_;
  int depth_;
  // Unit normals of the great circles through the four faces' edges a-b, b-c, c-a.
  std::array<std::array<Vec3, 3>, 4> face_edge_normals_;
};

}  // namespace planet::tools
