// The paper's own algorithm (Willemse & Hawick 2013, Algorithms 1-3), implemented faithfully as a
// whole-planet builder: a pointer quad-tree of triangle nodes, subdivided breadth-first N times,
// each new edge vertex shared with the neighbour through a lookup of the neighbour's path
// (getNode) and created only if the neighbour has not created it yet.
//
// It is slower and far hungrier than GenerateSubtree and exists as a proof: its vertices and
// triangles are bit-identical to the direct generator's (tests/generator/pointer_tree_test.cc),
// and it reads like the paper for those who know the paper.
#pragma once

#include <memory>

#include "planet/generator/planet.h"
#include "planet/generator/status.h"
#include "planet/generator/subtree.h"

namespace planet::generator {

class PointerTree {
 public:
  // Algorithm 1 then Algorithm 2 with `levels` = N >= 1 (the leaves are at level N).
  // Errors for N outside [1, kMaxSubtreeDepth].
  static StatusOr<PointerTree> Build(const Planet& planet, int levels);

  PointerTree(PointerTree&&) noexcept;
  PointerTree& operator=(PointerTree&&) noexcept;
  ~PointerTree();

  int levels() const;
  // The number of distinct vertex objects the tree allocated (each shared by up to six nodes).
  size_t vertex_count() const;

  // The leaves as a mesh in the layout of GenerateSubtree(planet, Path(), levels): the same
  // triangles in the same (quad-tree) order with the same vertices, bit for bit.
  Subtree ToSubtree() const;

 private:
  struct Impl;
  explicit PointerTree(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace planet::generator
