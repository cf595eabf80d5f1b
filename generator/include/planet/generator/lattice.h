// The planet as a graph of cells: the vertices of one leaf level with their neighbours, for
// simulations on the sphere (the paper's predator-prey and Daisyworld motivation).
//
// Order
// -----
// Vertices are numbered as in GenerateSubtree(planet, Path(), level) (subtree.h: face L's lattice
// in lattice order, then the vertices of T, C and R that earlier faces do not have), so vertex i
// is the same vertex as in the whole-planet mesh and every tile's vertex can be found by key.
// Each vertex lists its neighbours (the other ends of its mesh edges) counter-clockwise seen from
// outside the planet, starting with the neighbour of smallest index: six of them, three at the
// four tetrahedron corners (and at level 1, the tetrahedron itself, for all four vertices).
// The order is a pure function of the level: the same on every machine, seed and release.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "planet/generator/planet.h"
#include "planet/generator/status.h"
#include "planet/generator/vertex.h"

namespace planet::generator {

// The deepest lattice built in one call: 4^10 / 2 + 2 = 524,290 vertices (about 60 MB while
// building).
inline constexpr int kMaxLatticeLevel = 10;
// The value of an unused neighbour slot (corners have three).
inline constexpr uint32_t kNoNeighbour = 0xffffffffu;

struct Lattice {
  int level = 0;
  std::vector<Vertex> vertices;
  // neighbours[i]: vertex i's neighbours in the order above; unused slots are kNoNeighbour, last.
  std::vector<std::array<uint32_t, 6>> neighbours;

  // The number of used slots of vertex i: 6, or 3 at a tetrahedron corner.
  int degree(size_t i) const { return neighbours[i][3] == kNoNeighbour ? 3 : 6; }
};

// The lattice of leaf level `level` (1..kMaxLatticeLevel; out_of_range otherwise). O(4^level).
StatusOr<Lattice> BuildLattice(const Planet& planet, int level);

}  // namespace planet::generator
