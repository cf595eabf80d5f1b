// The pieces SurfaceAt and SurfaceAtBatch share (surface.cc, surface_descent.cc): input checks,
// the face choice, the descent through the quad-tree for several directions at once, and the
// leaf check that ends every query. One descent for both is what makes their answers equal.
#pragma once

#include "planet/generator/surface.h"
#include "planet/generator/vertex.h"

namespace planet::generator::internal {

inline Vec3d Sub(const Vec3d& p, const Vec3d& q) { return {p[0] - q[0], p[1] - q[1], p[2] - q[2]}; }
inline Vec3d Add(const Vec3d& p, const Vec3d& q) { return {p[0] + q[0], p[1] + q[1], p[2] + q[2]}; }
inline double Dot(const Vec3d& p, const Vec3d& q) {
  return p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
}
inline Vec3d Cross(const Vec3d& p, const Vec3d& q) {
  return {p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]};
}

// Out of range unless 1 <= leaf_level <= Path::kMaxLevel.
Status ValidateLevel(int leaf_level);

// `direction` scaled by a power of two (exactly) so that its largest component lies in
// [0.5, 1): the same ray, nothing overflows or underflows. Errors for a zero or non-finite one.
StatusOr<Vec3d> ScaledDirection(const Vec3d& direction, const char* name);

// The face whose cone holds the scaled direction `u` (the least rejecting one, for a ray along
// an edge or corner), with its corners.
Path ChooseFace(const Planet& planet, const Vec3d& u, NodeCorners& corners);

// Walks `lanes` descents together, one level at a time, so that the CPU overlaps their
// dependency chains: lane i starts at path[i] (all of one level, <= leaf_level) with corners[i]
// and ends at the leaf of `leaf_level` whose child cones hold u[i] (the descent's choice; the
// leaf check decides), with that leaf's corners (positions, heights and keys; morph heights are
// not kept). Each lane's result is what it would be alone. Instantiated for 1 and kBatchLanes.
inline constexpr int kBatchLanes = 8;
template <int lanes>
void DescendLanes(const Planet& planet, int leaf_level, const Vec3d* u, Path* path,
                  NodeCorners* corners);

// The answer for the scaled direction `u` given the leaf the descent reached: the leaf's own
// watertight test decides, stepping to neighbours when rounding put the descent an ulp off.
SurfacePoint SurfacePointFromLeaf(const Planet& planet, const Vec3d& u, Path leaf,
                                  NodeCorners corners);

}  // namespace planet::generator::internal
