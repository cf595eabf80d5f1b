// Vertex normals that are continuous across tiles.
//
// The normal of a vertex is the normalised sum of the face normals (cross products, so weighted by
// area) of every leaf around it at the subtree's leaf level — including the leaves of neighbouring
// tiles around its border vertices — added in increasing order of the leaves' packed path ids.
// That order is global, so every tile that holds a vertex computes the same bits for it, and a
// vertex on a border between two tiles of the same leaf level gets one normal from either; so do
// a larger tile or the whole planet with the same leaf level (tile P + X at depth d - 1 and tile P
// at depth d). Normals depend on the leaf level: a vertex's normal changes with the depth.
//
// Exactly, in binary64 without contraction: the face normal of a leaf with corners (a, b, c) is
// u × v with u = b - a, v = c - a, i.e. (uy*vz - uz*vy, uz*vx - ux*vz, ux*vy - uy*vx); the sum
// starts at (0, 0, 0) and adds the faces component by component (6 of them, 3 at the four
// tetrahedron vertices); with L = sqrt((sx*sx + sy*sy) + sz*sz) and i = 1 / L, the normal is
// (sx*i, sy*i, sz*i). A zero or non-finite L (degenerate leaves) falls back to the vertex's radial
// direction, its position divided by its norm, and to (0, 0, 1) for a vertex at the centre.
#pragma once

#include <array>
#include <vector>

#include "planet/generator/planet.h"
#include "planet/generator/subtree.h"

namespace planet::generator {

using Normal = std::array<double, 3>;

// One unit normal per vertex of `subtree` (which must have been generated from `planet`).
// Border vertices look up the leaves of the neighbouring tiles that touch them (the edge
// neighbours' strips along the shared edges, and the leaves around the three corners), generated
// on the fly by the three-adjacency rules: O(level + size) in all.
std::vector<Normal> ComputeVertexNormals(const Planet& planet, const Subtree& subtree);

}  // namespace planet::generator
