// Direct subtree generation. It produces exactly the vertices of the paper's breadth-first
// subdivision (Willemse & Hawick 2013, Algorithms 2-4) restricted to one node: the node's corners
// come from a walk down its path (ComputeNodeCorners), then the lattice is refined level by level,
// every new vertex displaced from its own edge's endpoints with the key it has everywhere.
#include "planet/generator/subtree.h"

#include <array>
#include <cassert>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "displacement_inl.h"

namespace planet::generator {
namespace {

// Packed key words of a lattice point, (a | b << 32) and (c | d << 32).
struct KeyWords {
  uint64_t ab = 0, cd = 0;
};

uint64_t PackSigned(int64_t low, int64_t high) {
  // Two's-complement wrap-around is exact here: the packed key is linear in the weights and
  // every lattice point's true packed value lies in [0, 2^64).
  return static_cast<uint64_t>(low) + (static_cast<uint64_t>(high) << 32);
}

// Fills `out` with the lattice vertices of a non-root node's subtree.
void GenerateLattice(const Planet& planet, Path path, int depth, std::vector<Vertex>& out) {
  assert(!path.is_root());
  const NodeCorners corners = ComputeNodeCorners(planet, path);
  const uint32_t n = uint32_t{1} << depth;
  out.resize(LatticeIndex(n, n) + 1);
  Vertex* v = out.data();
  v[0] = corners.vertex[0];
  v[LatticeIndex(n, n)] = corners.vertex[1];
  v[LatticeIndex(n, 0)] = corners.vertex[2];

  // key(r, k) = key(a) + r * (c - a) / n + k * (b - c) / n, exact: a node at level L has weights
  // that are multiples of 2^(kLatticeBits - L + 1), and L + depth <= kMaxLevel.
  const auto& wa = corners.key[0].w;
  const auto& wb = corners.key[1].w;
  const auto& wc = corners.key[2].w;
  std::array<int64_t, 4> row_step, col_step;
  for (int i = 0; i < 4; ++i) {
    row_step[i] = (int64_t{wc[i]} - int64_t{wa[i]}) / int64_t{n};
    col_step[i] = (int64_t{wb[i]} - int64_t{wc[i]}) / int64_t{n};
  }
  const KeyWords base{PackSigned(wa[0], wa[1]), PackSigned(wa[2], wa[3])};
  const KeyWords per_row{PackSigned(row_step[0], row_step[1]),
                         PackSigned(row_step[2], row_step[3])};
  const KeyWords per_col{PackSigned(col_step[0], col_step[1]),
                         PackSigned(col_step[2], col_step[3])};
  const uint64_t seed_key = planet.seed_key();

  // Each pass halves the spacing: it subdivides every node of one level at once.
  int node_level = path.level();
  for (uint32_t s = n / 2; s >= 1; s /= 2, ++node_level) {
    const double dh = planet.delta_height(node_level);
    const uint32_t t = 2 * s;
    for (uint32_t r = 0; r <= n; r += s) {
      const size_t row = LatticeIndex(r, 0);
      const uint64_t row_ab = base.ab + r * per_row.ab;
      const uint64_t row_cd = base.cd + r * per_row.cd;
      auto hash_at = [&](uint32_t k) {
        return internal::HashKeyWords(seed_key, row_ab + k * per_col.ab, row_cd + k * per_col.cd);
      };
      if (r % t == 0) {
        // Midpoints of the horizontal (b-c direction) edges of this row.
        for (uint32_t k = s; k < r; k += t) {
          internal::DisplaceMidpoint(dh, hash_at(k), v[row + k - s], v[row + k + s], v[row + k]);
        }
      } else {
        const size_t up = LatticeIndex(r - s, 0);
        const size_t down = LatticeIndex(r + s, 0);
        // Midpoints of the edges along a-c, then along a-b.
        for (uint32_t k = 0; k <= r; k += t) {
          internal::DisplaceMidpoint(dh, hash_at(k), v[up + k], v[down + k], v[row + k]);
        }
        for (uint32_t k = s; k <= r; k += t) {
          internal::DisplaceMidpoint(dh, hash_at(k), v[up + k - s], v[down + k + s], v[row + k]);
        }
      }
    }
  }
}

struct LatticeCoord {
  uint32_t r, k;
};

LatticeCoord Mid(LatticeCoord p, LatticeCoord q) { return {(p.r + q.r) / 2, (p.k + q.k) / 2}; }

void EmitLeaves(LatticeCoord a, LatticeCoord b, LatticeCoord c, int levels,
                std::vector<Triangle>& out) {
  if (levels == 0) {
    out.push_back({static_cast<uint32_t>(LatticeIndex(a.r, a.k)),
                   static_cast<uint32_t>(LatticeIndex(b.r, b.k)),
                   static_cast<uint32_t>(LatticeIndex(c.r, c.k))});
    return;
  }
  const LatticeCoord ab = Mid(a, b), bc = Mid(b, c), ca = Mid(c, a);
  EmitLeaves(ca, bc, c, levels - 1, out);   // L
  EmitLeaves(a, ab, ca, levels - 1, out);   // T
  EmitLeaves(bc, ca, ab, levels - 1, out);  // C
  EmitLeaves(ab, b, bc, levels - 1, out);   // R
}

std::vector<Triangle> BuildLatticeTriangles(int depth) {
  const uint32_t n = uint32_t{1} << depth;
  std::vector<Triangle> triangles;
  triangles.reserve(SubtreeTriangleCount(depth));
  EmitLeaves({0, 0}, {n, n}, {n, 0}, depth, triangles);
  return triangles;
}

// Index lists up to this depth (4^10 triangles, 12 MiB) are kept once built.
constexpr int kMaxCachedDepth = 10;

const std::vector<Triangle>& CachedLatticeTriangles(int depth) {
  static std::array<std::once_flag, kMaxCachedDepth + 1> once;
  static std::array<std::unique_ptr<const std::vector<Triangle>>, kMaxCachedDepth + 1> cache;
  std::call_once(once[depth], [depth] {
    cache[depth] = std::make_unique<const std::vector<Triangle>>(BuildLatticeTriangles(depth));
  });
  return *cache[depth];
}

struct KeyHash {
  size_t operator()(const KeyWords& key) const {
    return static_cast<size_t>(internal::Mix64(key.ab ^ internal::Mix64(key.cd)));
  }
};
struct KeyEqual {
  bool operator()(const KeyWords& x, const KeyWords& y) const {
    return x.ab == y.ab && x.cd == y.cd;
  }
};

// The whole planet: the four faces, sharing the vertices of the tetrahedron's edges.
void GenerateRoot(const Planet& planet, int depth, Subtree& out) {
  const int face_depth = depth - 1;
  const uint32_t n = uint32_t{1} << face_depth;
  const std::vector<Triangle> face_triangles = LatticeTriangles(face_depth);
  std::unordered_map<KeyWords, uint32_t, KeyHash, KeyEqual> edge_vertices;
  std::vector<Vertex> face_vertices;
  std::vector<uint32_t> remap;
  out.vertices.reserve(SubtreeVertexCount(Path(), depth));
  out.triangles.reserve(SubtreeTriangleCount(depth));
  for (int face = 0; face < 4; ++face) {
    const Path face_path = Path().child(static_cast<Child>(face));
    GenerateLattice(planet, face_path, face_depth, face_vertices);
    const NodeCorners corners = ComputeNodeCorners(planet, face_path);
    remap.resize(face_vertices.size());
    // A face's vertex is shared with another face exactly when it lies on the face's boundary:
    // look those up by key; copy the interior of each row in one piece.
    auto add_edge_vertex = [&](uint32_t r, uint32_t k) {
      std::array<uint32_t, 4> w;
      for (int i = 0; i < 4; ++i) {
        w[i] = static_cast<uint32_t>((uint64_t{n - r} * corners.key[0].w[i] +
                                      uint64_t{r - k} * corners.key[2].w[i] +
                                      uint64_t{k} * corners.key[1].w[i]) >>
                                     face_depth);
      }
      const KeyWords key{internal::PackWeights(w[0], w[1]), internal::PackWeights(w[2], w[3])};
      const size_t local = LatticeIndex(r, k);
      auto [it, inserted] =
          edge_vertices.try_emplace(key, static_cast<uint32_t>(out.vertices.size()));
      if (inserted) out.vertices.push_back(face_vertices[local]);
      remap[local] = it->second;
    };
    for (uint32_t r = 0; r <= n; ++r) {
      add_edge_vertex(r, 0);
      if (r == 0) continue;
      if (r == n) {
        for (uint32_t k = 1; k <= r; ++k) add_edge_vertex(r, k);
        continue;
      }
      const size_t first = LatticeIndex(r, 1);
      const uint32_t base = static_cast<uint32_t>(out.vertices.size());
      out.vertices.insert(out.vertices.end(), face_vertices.begin() + first,
                          face_vertices.begin() + first + (r - 1));
      for (uint32_t k = 1; k < r; ++k) remap[first + k - 1] = base + k - 1;
      add_edge_vertex(r, r);
    }
    const size_t first_triangle = out.triangles.size();
    out.triangles.resize(first_triangle + face_triangles.size());
    Triangle* dst = out.triangles.data() + first_triangle;
    for (const Triangle& t : face_triangles) *dst++ = {remap[t[0]], remap[t[1]], remap[t[2]]};
  }
}

}  // namespace

size_t SubtreeTriangleCount(int depth) { return size_t{1} << (2 * depth); }

size_t SubtreeVertexCount(Path path, int depth) {
  if (path.is_root()) return SubtreeTriangleCount(depth) / 2 + 2;
  const size_t n = size_t{1} << depth;
  return (n + 1) * (n + 2) / 2;
}

Status ValidateSubtree(Path path, int depth) {
  if (depth < 0 || depth > kMaxSubtreeDepth) {
    return Status::OutOfRange("depth must be between 0 and " + std::to_string(kMaxSubtreeDepth));
  }
  if (path.level() + depth > Path::kMaxLevel) {
    return Status::OutOfRange("level " + std::to_string(path.level()) + " + depth " +
                              std::to_string(depth) + " exceeds the maximum level " +
                              std::to_string(Path::kMaxLevel));
  }
  if (path.is_root() && depth == 0) {
    return Status::InvalidArgument(
        "the root (the tetrahedron's net) has no triangle of its own; its subtree needs depth >= "
        "1");
  }
  return Status::Ok();
}

StatusOr<Subtree> GenerateSubtree(const Planet& planet, Path path, int depth) {
  if (Status status = ValidateSubtree(path, depth); !status.ok()) return status;
  Subtree out;
  out.path = path;
  out.depth = depth;
  if (path.is_root()) {
    GenerateRoot(planet, depth, out);
  } else {
    GenerateLattice(planet, path, depth, out.vertices);
    out.triangles = LatticeTriangles(depth);
  }
  return out;
}

Path LeafPath(Path path, int depth, size_t index) {
  assert(index < SubtreeTriangleCount(depth));
  for (int j = depth - 1; j >= 0; --j) {
    path = path.child(static_cast<Child>((index >> (2 * j)) & 3));
  }
  return path;
}

std::vector<Triangle> LatticeTriangles(int depth) {
  assert(depth >= 0 && depth <= kMaxSubtreeDepth);
  if (depth <= kMaxCachedDepth) return CachedLatticeTriangles(depth);
  return BuildLatticeTriangles(depth);
}

}  // namespace planet::generator
