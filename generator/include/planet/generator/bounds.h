// Analytic bounds of a node's subtree, computed from the node's corners alone (O(level)),
// without generating it: for level-of-detail selection and culling.
//
// Every vertex below a node is a displaced midpoint of two vertices below it; a vertex created by
// subdividing a node at level k moves by at most Δh(k)/2 from the mean height of its edge, so the
// heights below a node at level L stay within the corners' height range widened by the remaining
// series  Σ_{k=L}^{kMaxLevel-1} Δh(k)/2  (summed from Planet::delta_height, so it follows the
// fine-scale schedule too; without it a geometric series, V R^L (1 - R^(30-L)) / (2 (1 - R)),
// or (30 - L) V / 2 for R = 1). The root's own subdivision adds the undisplaced tetrahedron
// vertices, so its series starts at k = 1. While every radius 1 + h stays positive, every new
// vertex lies along the sum of its edge's endpoints, so all directions stay inside the spherical
// triangle of the node's corners; bounds.cc derives the sphere and the geometric error from that.
#pragma once

#include <array>

#include "planet/generator/path.h"
#include "planet/generator/planet.h"

namespace planet::generator {

struct NodeBounds {
  // Distances from the planet's centre: no vertex of the subtree, at any depth, is closer than
  // min_radius or farther than max_radius. (1 + height widened by the series; if the series can
  // drive 1 + height through zero, as with R near 1, min_radius is 0.)
  double min_radius = 0;
  double max_radius = 0;
  std::array<double, 3> center{};  // a sphere containing every vertex of the subtree
  double radius = 0;
  // An upper bound on the distance from any vertex of the subtree (at any depth) to the node's own
  // flat triangle (its three corners' positions): the error of drawing the node instead of its
  // subtree. For the root, whose triangle is the single point a, that is max_radius + 1, and its
  // sphere is the one about the origin with radius max_radius.
  double geometric_error = 0;
};

// Conservative for every depth down to Path::kMaxLevel, rounding included (padded by 1e-12
// relative). O(level): it walks the path once for the corners.
NodeBounds ComputeNodeBounds(const Planet& planet, Path path);

// The series above for a node at `level` (0 <= level <= kMaxLevel): the most the subdivisions
// below it can move a height away from its corners' range, rounding not included. Queries that
// walk the tree (surface.h) bound a node's subtree with it and the corners they already have.
double SubtreeHeightSpread(const Planet& planet, int level);

}  // namespace planet::generator
