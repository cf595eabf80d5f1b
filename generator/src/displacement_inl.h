// The inner step shared by every generator in this library (subtree, node corners, the paper's
// pointer tree): one vertex hash and one displaced midpoint. It lives in one inline header so
// that all of them run the very same floating-point operations, which is what makes their
// results bit-identical. docs/generation.md is the normative description; keep them in step.
#pragma once

#include <cmath>
#include <cstdint>

#include "planet/generator/vertex.h"

namespace planet::generator::internal {

// Stafford's "Mix13" finaliser, as used by SplitMix64.
inline uint64_t Mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// The key words: weights (a, b) and (c, d) packed low word first.
inline uint64_t PackWeights(uint32_t low, uint32_t high) {
  return uint64_t{low} | (uint64_t{high} << 32);
}

inline uint64_t HashKeyWords(uint64_t seed_key, uint64_t ab, uint64_t cd) {
  return Mix64(Mix64(seed_key ^ ab) ^ cd);
}

inline double ToUnitInterval(uint64_t hash) { return static_cast<double>(hash >> 11) * 0x1.0p-53; }

// Paper Algorithm 3 (one edge) with Algorithm 4, from the edge's sum s = p + q and its ends'
// heights: the new vertex lies along s at radius mean-radius(p, q) + a uniform displacement
// (u - 0.5)·dh, u = ToUnitInterval(hash). Every operation is written out in the order the spec
// gives; the compiler must not contract them (-ffp-contract=off). Scalars in and out, so that
// code walking several descents at once can run it over arrays (the compiler vectorises it; the
// IEEE operations are the same one by one).
inline void DisplaceEdgeSum(double dh, double u, double sx, double sy, double sz, double p_height,
                            double q_height, double& x, double& y, double& z, double& out_height,
                            double& morph_height) {
  const double length = std::sqrt(sx * sx + sy * sy + sz * sz);
  const double offset = (p_height + q_height) * 0.5;
  const double displacement = (u - 0.5) * dh;
  const double height = offset + displacement;
  const double scale = (1.0 + height) / length;
  x = sx * scale;
  y = sy * scale;
  z = sz * scale;
  out_height = height;
  morph_height = offset;
}

// The displaced midpoint of edge p-q, whose key hashes to `hash`.
inline void DisplaceMidpoint(double dh, uint64_t hash, const Vertex& p, const Vertex& q,
                             Vertex& out) {
  DisplaceEdgeSum(dh, ToUnitInterval(hash), p.x + q.x, p.y + q.y, p.z + q.z, p.height, q.height,
                  out.x, out.y, out.z, out.height, out.morph_height);
}

}  // namespace planet::generator::internal
