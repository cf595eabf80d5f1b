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

// glb and drc carry grid values (steps of PositionStep, relative to the tile's grid origin) as
// float32, exact only below 2^24: the encoders keep them below 2^22 in magnitude, so that the
// padding value and Draco's (q * step + min) are exact too. A glb or drc tile whose positions or
// heights would need more is an out_of_range status (fpt has no such limit; docs/api.md §5).
inline constexpr int64_t kMaxGridSteps = int64_t{1} << 22;

// The bits needed to cover `extent` (the largest bounding-box side of the quantised values) in
// steps of at most `step`: ceil(log2(extent / step + 1)), at least 1. Draco takes at most 30.
int QuantizationBits(double extent, double step);

}  // namespace planet::proto
