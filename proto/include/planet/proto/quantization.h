// Quantisation, common to all formats (proto/SPEC.md, "Quantisation").
//
// The position step of a tile depends on its leaf level only: 2^-(leaf_level + 8) planet radii.
// Leaves at level l have edges of at least ~1.2 * 2^-l (the geodesic subdivision's shortest,
// near the tetrahedron's corners), so the largest rounding error, sqrt(3)/2 steps, stays below
// 0.3 % of the smallest edge at every level from 1 to 30. Because the step is the same for every
// tile of a leaf level, two neighbouring tiles quantise a shared border vertex identically.
#pragma once

#include <cstdint>

namespace planet::proto {

// 2^-(leaf_level + 8), exact.
double PositionStep(int leaf_level);

// The bits needed to cover `extent` (the largest bounding-box side of the quantised values) in
// steps of at most `step`: ceil(log2(extent / step + 1)), at least 1. Draco takes at most 30.
int QuantizationBits(double extent, double step);

}  // namespace planet::proto
