// Analytic bounds of a node's subtree, computed from the node's corners alone (O(level)),
// without generating it: for level-of-detail selection and culling.
//
// Every vertex below a node is a displaced midpoint of two vertices below it; a vertex created by
// subdividing a node at level k moves by at most Δh(k)/2 from the mean height of its edge, so the
// heights below a node at level L stay within the corners' height range widened by the remaining
// series  Σ_{k=L}^{kMaxLevel-1} Δh(k)/2  (a geometric series, V R^L (1 - R^(30-L)) / (2 (1 - R))).
// Every new vertex lies along the sum of its edge's endpoints, so all directions stay inside the
// spherical triangle of the node's corners.
#pragma once

#include <array>

#include "planet/generator/path.h"
#include "planet/generator/planet.h"

namespace planet::generator {

struct NodeBounds {
  double min_radius = 0;  // no vertex of the subtree, at any depth, is closer to the centre
  double max_radius = 0;  // ... or farther
  std::array<double, 3> center{};  // a sphere containing every vertex of the subtree
  double radius = 0;
  // An upper bound on the distance from any vertex of the subtree (at any depth) to the node's own
  // flat triangle: the error of drawing the node instead of its subtree.
  double geometric_error = 0;
};

// Conservative for every depth down to Path::kMaxLevel, rounding included.
NodeBounds ComputeNodeBounds(const Planet& planet, Path path);

}  // namespace planet::generator
