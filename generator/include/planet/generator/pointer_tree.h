// The paper's own algorithm (Willemse & Hawick 2013, Algorithms 1-4), implemented faithfully as a
// whole-planet builder: a pointer quad-tree of triangle nodes, subdivided breadth-first N times,
// each new edge vertex shared with the neighbour through a lookup of the neighbour's path
// (getNode) and created only if the neighbour has not created it yet. Vertices are heap objects
// shared by pointer, six leaves to a vertex (three at the tetrahedron's four corners).
//
// It is slower and far hungrier than GenerateSubtree and exists as a proof: its vertices and
// triangles are bit-identical to the direct generator's (tests/generator/pointer_tree_test.cc),
// and it reads like the paper for those who know the paper. generator/src/pointer_tree.cc lists
// where the paper's text needed interpreting.
//
// Memory: 56 bytes per node ((4^(N+2) - 1) / 3 nodes, the root included) and 64 per vertex
// (4^(N+1) / 2 + 2 vertices): about 1.8 GB for Fig. 9 (N = 11).
#pragma once

#include <cstddef>
#include <memory>

#include "planet/generator/planet.h"
#include "planet/generator/status.h"
#include "planet/generator/subtree.h"

namespace planet::generator {

class PointerTree {
 public:
  // Algorithm 1, then Algorithm 2 with N = `subdivisions`, the paper's "levels of subdivision"
  // (its Fig. 9 has 11). Algorithm 1 already makes the faces (level 1), so the leaves are at level
  // N + 1 and there are 4^(N+1) of them: 16.8 M for Fig. 9. The paper requires N >= 1; N = 0, the
  // bare tetrahedron, is allowed. An OutOfRange error for N outside [0, kMaxSubtreeDepth - 1] (or
  // if memory runs out); never an exception.
  static StatusOr<PointerTree> Build(const Planet& planet, int subdivisions);

  // Moved-from trees may only be destroyed or assigned to.
  PointerTree(PointerTree&&) noexcept;
  PointerTree& operator=(PointerTree&&) noexcept;
  ~PointerTree();

  int subdivisions() const;
  // The leaves' level: subdivisions() + 1.
  int leaf_level() const;
  // The number of distinct vertex objects the tree allocated: 4^(N+1) / 2 + 2 when every shared
  // vertex was found through the neighbour lookup and none was made twice.
  size_t vertex_count() const;

  // The leaves as a mesh in the layout of GenerateSubtree(planet, Path(), leaf_level()): the same
  // triangles in the same (quad-tree) order with the same vertices, bit for bit. The mesh numbers
  // the vertex objects themselves: two triangles share a vertex index exactly when the two leaves
  // share the vertex object.
  Subtree ToSubtree() const;

 private:
  struct Impl;
  explicit PointerTree(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace planet::generator
