// Point location by direction: the node of a given level under a direction from the planet's
// centre, found by one descent from the faces (3 midpoints a level, no tree).
//
// Every vertex lies along the sum of its edge's endpoints, so a node's four children tile its
// spherical triangle exactly (up to rounding), and the node whose spherical triangle holds the
// direction is found level by level with great-circle sign tests. On a shared edge either side
// may be returned.
#pragma once

#include <array>

#include "planet/generator/path.h"
#include "planet/generator/planet.h"

namespace planet::generator {

// The node of `level` whose spherical triangle contains `direction`.
// Preconditions: 1 <= level <= Path::kMaxLevel; direction finite and non-zero.
Path NodeUnder(const Planet& planet, const std::array<double, 3>& direction, int level);

}  // namespace planet::generator
