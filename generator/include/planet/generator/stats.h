// Whole-planet statistics: height range, sea level for a water fraction, mesh uniformity.
#pragma once

#include "planet/generator/planet.h"
#include "planet/generator/status.h"
#include "planet/generator/subtree.h"

namespace planet::generator {

struct PlanetStats {
  int level = 0;  // the leaves' level
  size_t vertices = 0;
  size_t triangles = 0;
  double min_height = 0;
  double max_height = 0;
  // The height below which `water_fraction` of the surface lies, by area: each triangle's area
  // is shared equally by its three vertices and the vertices' areas are summed in height order.
  double sea_level = 0;
  double water_fraction = 0;
  // Largest over smallest triangle area at `level`, for the displaced mesh and for the plain
  // geodesic subdivision of the tetrahedron (no displacement): the paper's "reasonably uniform".
  double area_ratio = 0;
  double geodesic_area_ratio = 0;
};

// The sea level of a mesh for a water fraction in [0, 1], by area (see PlanetStats::sea_level).
double SeaLevel(const Subtree& mesh, double water_fraction);

// Generates the whole planet at `level` (1..kMaxSubtreeDepth) and measures it. Errors for a level
// out of range or a water fraction outside [0, 1].
StatusOr<PlanetStats> ComputePlanetStats(const Planet& planet, int level, double water_fraction);

}  // namespace planet::generator
