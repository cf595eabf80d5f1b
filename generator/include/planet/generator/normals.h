// Vertex normals that are continuous across tiles.
//
// The normal of a vertex is the normalised sum of the face normals (cross products, so weighted by
// area) of every leaf around it at the subtree's leaf level — including the leaves of neighbouring
// tiles around its border vertices — added in increasing order of the leaves' packed path ids.
// That order is global, so every tile that holds a vertex computes the same bits for it, and a
// vertex on a border between two tiles of the same leaf level gets one normal from either.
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
