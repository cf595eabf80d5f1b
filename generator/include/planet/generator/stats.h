// Whole-planet statistics: height range, sea level for a water fraction, mesh uniformity.
#pragma once

#include "planet/generator/planet.h"
#include "planet/generator/status.h"
#include "planet/generator/subtree.h"

namespace planet::generator {

struct PlanetStats {
  // The leaves' level. The tetrahedron's faces are level 1, so level N + 1 is the paper's N levels
  // of subdivision: its Fig. 9 planet (N = 11, 16.8 M triangles) is level 12.
  int level = 0;
  size_t vertices = 0;
  size_t triangles = 0;
  double min_height = 0;
  double max_height = 0;
  // The height below which `water_fraction` of the surface lies, by area: see SeaLevel.
  double sea_level = 0;
  double water_fraction = 0;
  // Largest over smallest flat triangle area at `level`, for the displaced mesh and for the plain
  // geodesic subdivision of the tetrahedron (normalised midpoints, no displacement): the paper's
  // "reasonably uniform". The geodesic ratio depends on the level alone (1 at level 1, the
  // tetrahedron itself).
  double area_ratio = 0;
  double geodesic_area_ratio = 0;
};

// The sea level of a mesh for a water fraction, by area. Each vertex carries a third of the flat
// area of every triangle it belongs to; with the vertices sorted by height, the sea level is the
// lowest vertex height h at which the area of the vertices with height <= h reaches
// water_fraction of the total. So  area(height < sea) < f * total <= area(height <= sea)  for
// 0 < f < 1; f <= 0 gives the minimum height, f >= 1 the maximum. NaN for a NaN fraction or an
// empty mesh. O(V log V) time, 16 bytes per vertex of scratch.
double SeaLevel(const Subtree& mesh, double water_fraction);

// Generates the whole planet, GenerateSubtree(planet, Path(), level), and measures it. Errors for a
// level outside 1..kMaxSubtreeDepth (out_of_range) or a water fraction outside [0, 1] or NaN
// (invalid_argument).
StatusOr<PlanetStats> ComputePlanetStats(const Planet& planet, int level, double water_fraction);

}  // namespace planet::generator
