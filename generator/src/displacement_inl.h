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

// Paper Algorithm 3 (one edge) with Algorithm 4: the new vertex lies along p + q at radius
// mean-radius(p, q) + a uniform displacement in [-dh/2, dh/2). Every operation is written out in
// the order the spec gives; the compiler must not contract them (-ffp-contract=off).
inline void DisplaceMidpoint(double dh, uint64_t hash, const Vertex& p, const Vertex& q,
                             Vertex& out) {
  const double sx = p.x + q.x;
  const double sy = p.y + q.y;
  const double sz = p.z + q.z;
  const double length = std::sqrt(sx * sx + sy * sy + sz * sz);
  const double offset = (p.height + q.height) * 0.5;
  const double displacement = (ToUnitInterval(hash) - 0.5) * dh;
  const double height = offset + displacement;
  const double scale = (1.0 + height) / length;
  out.x = sx * scale;
  out.y = sy * scale;
  out.z = sz * scale;
  out.height = height;
  out.morph_height = offset;
}

}  // namespace planet::generator::internal
