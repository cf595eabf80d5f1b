// SurfaceAt's descent from a face to the leaf, for several directions at once, and
// SurfaceAtBatch on top of it. A descent is a dependency chain (the child chosen at one level
// keys the hashes and divisions of the next), so one query alone leaves much of the CPU idle;
// interleaving kBatchLanes of them level by level fills it. Every midpoint is displaced by the
// tiles' own code (displacement_inl.h, DisplaceEdgeSum), so the corners are theirs, bit for bit.
#include <algorithm>
#include <cstdint>

#include "displacement_inl.h"
#include "surface_internal.h"

namespace planet::generator {
namespace internal {
namespace {

// The lattice midpoint of two keys packed as the hash reads them (weights (a, b) or (c, d), low
// word first): every 32-bit word halved and added, as LatticeMidpoint does (the mask drops the
// bit the shift moves across words; weights are at most 2^30, so no sum carries into the next).
uint64_t PackedKeyMidpoint(uint64_t p, uint64_t q) {
  constexpr uint64_t kHalves = 0x7fffffff7fffffffULL;
  return ((p >> 1) & kHalves) + ((q >> 1) & kHalves);
}

// The descents' state, one array entry per lane (structure of arrays, so that the compiler
// vectorises the floating-point passes across lanes). Slots 0-2: the node's corners a, b, c;
// 3-5: the midpoints of a-b, b-c, c-a.
template <int lanes>
struct LaneNodes {
  double x[6][lanes], y[6][lanes], z[6][lanes], height[6][lanes];
  uint64_t key_ab[6][lanes], key_cd[6][lanes];  // packed weights, as PackedKeyMidpoint
};

}  // namespace

// Each level runs in passes over the lanes: choose the child (the centre one (bc, ca, ab) unless
// u lies beyond one of its edges, whose planes are spanned by the edge sums a + b, ..., the
// midpoints' directions), hash the three midpoints' keys, displace them, keep the child's
// corners. All three midpoints are computed and the child's picked by index, with no branch on
// the child: the choices are random, and mispredicted branches would cost more than the third
// midpoint. Ties and rounding in the choice only matter within ulps of a plane; the leaf check
// decides.
template <int lanes>
void DescendLanes(const Planet& planet, int leaf_level, const Vec3d* u, Path* path,
                  NodeCorners* corners) {
  LaneNodes<lanes> n;
  double ux[lanes], uy[lanes], uz[lanes];
  for (int l = 0; l < lanes; ++l) {
    ux[l] = u[l][0], uy[l] = u[l][1], uz[l] = u[l][2];
    for (int k = 0; k < 3; ++k) {
      const Vertex& v = corners[l].vertex[k];
      n.x[k][l] = v.x, n.y[k][l] = v.y, n.z[k][l] = v.z, n.height[k][l] = v.height;
      const auto& w = corners[l].key[k].w;
      n.key_ab[k][l] = PackWeights(w[0], w[1]);
      n.key_cd[k][l] = PackWeights(w[2], w[3]);
    }
  }
  const uint64_t seed_key = planet.seed_key();
  constexpr int kEdges[3][2] = {{0, 1}, {1, 2}, {2, 0}};
  // path.h: L = (ca, bc, c), T = (a, ab, ca), C = (bc, ca, ab), R = (ab, b, bc).
  constexpr int kSlots[4][3] = {{5, 4, 2}, {0, 3, 5}, {4, 5, 3}, {3, 1, 4}};
  for (int level = path[0].level(); level < leaf_level; ++level) {
    const double dh = planet.delta_height(level);
    // The edge sums a + b, b + c, c + a: the choice's planes and the midpoints' directions.
    double sx[3][lanes], sy[3][lanes], sz[3][lanes];
    int child[lanes];
    for (int l = 0; l < lanes; ++l) {
      for (int e = 0; e < 3; ++e) {
        const int i = kEdges[e][0], j = kEdges[e][1];
        sx[e][l] = n.x[i][l] + n.x[j][l];
        sy[e][l] = n.y[i][l] + n.y[j][l];
        sz[e][l] = n.z[i][l] + n.z[j][l];
      }
      const Vec3d ab = {sx[0][l], sy[0][l], sz[0][l]}, bc = {sx[1][l], sy[1][l], sz[1][l]};
      const Vec3d ca = {sx[2][l], sy[2][l], sz[2][l]}, ul = {ux[l], uy[l], uz[l]};
      // u · (p × q) as u · (p × (q - p)): the same in exact arithmetic, and accurate for a small
      // node, where p and q are nearly parallel and p × q would cancel.
      const double beyond_top = Dot(ul, Cross(ca, Sub(ab, ca)));    // the centre's weight of bc
      const double beyond_right = Dot(ul, Cross(ab, Sub(bc, ab)));  // ... of ca
      const double beyond_left = Dot(ul, Cross(bc, Sub(ca, bc)));   // ... of ab
      // The most negative weight picks the child, ties to the earlier test; flags, not branches.
      const bool top = beyond_top < 0;
      const double least_top = top ? beyond_top : 0.0;
      const bool right = beyond_right < least_top;
      const double least = right ? beyond_right : least_top;
      const bool left = beyond_left < least;
      child[l] =
          left ? static_cast<int>(Child::kLeft)
               : (right ? static_cast<int>(Child::kRight)
                        : (top ? static_cast<int>(Child::kTop) : static_cast<int>(Child::kCentre)));
    }
    double unit[3][lanes];
    for (int e = 0; e < 3; ++e) {
      const int i = kEdges[e][0], j = kEdges[e][1];
      for (int l = 0; l < lanes; ++l) {
        const uint64_t ab = PackedKeyMidpoint(n.key_ab[i][l], n.key_ab[j][l]);
        const uint64_t cd = PackedKeyMidpoint(n.key_cd[i][l], n.key_cd[j][l]);
        n.key_ab[3 + e][l] = ab;
        n.key_cd[3 + e][l] = cd;
        unit[e][l] = ToUnitInterval(HashKeyWords(seed_key, ab, cd));
      }
    }
    for (int e = 0; e < 3; ++e) {
      const int i = kEdges[e][0], j = kEdges[e][1];
      for (int l = 0; l < lanes; ++l) {
        double morph_height;
        DisplaceEdgeSum(dh, unit[e][l], sx[e][l], sy[e][l], sz[e][l], n.height[i][l],
                        n.height[j][l], n.x[3 + e][l], n.y[3 + e][l], n.z[3 + e][l],
                        n.height[3 + e][l], morph_height);
      }
    }
    for (int l = 0; l < lanes; ++l) {
      const int* slot = kSlots[child[l]];
      auto keep = [&](auto& field) {
        const auto a = field[slot[0]][l], b = field[slot[1]][l], c = field[slot[2]][l];
        field[0][l] = a, field[1][l] = b, field[2][l] = c;
      };
      keep(n.x), keep(n.y), keep(n.z), keep(n.height), keep(n.key_ab), keep(n.key_cd);
      path[l] = path[l].child(static_cast<Child>(child[l]));
    }
  }
  for (int l = 0; l < lanes; ++l) {
    for (int k = 0; k < 3; ++k) {
      corners[l].vertex[k] = {n.x[k][l], n.y[k][l], n.z[k][l], n.height[k][l], 0.0};
      const uint64_t ab = n.key_ab[k][l], cd = n.key_cd[k][l];
      corners[l].key[k].w = {static_cast<uint32_t>(ab), static_cast<uint32_t>(ab >> 32),
                             static_cast<uint32_t>(cd), static_cast<uint32_t>(cd >> 32)};
    }
  }
}

template void DescendLanes<1>(const Planet&, int, const Vec3d*, Path*, NodeCorners*);
template void DescendLanes<kBatchLanes>(const Planet&, int, const Vec3d*, Path*, NodeCorners*);

}  // namespace internal

std::vector<StatusOr<SurfacePoint>> SurfaceAtBatch(const Planet& planet,
                                                   std::span<const Vec3d> directions,
                                                   int leaf_level) {
  std::vector<StatusOr<SurfacePoint>> out;
  out.reserve(directions.size());
  if (Status s = internal::ValidateLevel(leaf_level); !s.ok()) {
    out.assign(directions.size(), s);
    return out;
  }
  constexpr int kLanes = internal::kBatchLanes;
  for (size_t first = 0; first < directions.size(); first += kLanes) {
    const size_t count = std::min<size_t>(kLanes, directions.size() - first);
    // A group's bad or missing entries walk a stand-in direction; only good ones are kept.
    Vec3d u[kLanes];
    bool good[kLanes] = {};
    size_t first_good = kLanes;
    for (size_t l = 0; l < count; ++l) {
      auto scaled = internal::ScaledDirection(directions[first + l], "direction");
      if (!scaled.ok()) {
        out.emplace_back(scaled.status());
        continue;
      }
      out.emplace_back(SurfacePoint{});
      u[l] = *scaled;
      good[l] = true;
      first_good = std::min(first_good, l);
    }
    if (first_good == kLanes) continue;
    Path path[kLanes];
    NodeCorners corners[kLanes];
    for (size_t l = 0; l < kLanes; ++l) {
      if (!good[l]) u[l] = u[first_good];
      path[l] = internal::ChooseFace(planet, u[l], corners[l]);
    }
    internal::DescendLanes<kLanes>(planet, leaf_level, u, path, corners);
    for (size_t l = 0; l < count; ++l) {
      if (good[l]) {
        out[first + l] = internal::SurfacePointFromLeaf(planet, u[l], path[l], corners[l]);
      }
    }
  }
  return out;
}

}  // namespace planet::generator
