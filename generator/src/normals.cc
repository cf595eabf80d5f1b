// Vertex normals continuous across tiles (normals.h).
//
// A vertex's normal is the sum, in increasing packed path id, of the face normals of every leaf
// around it at the subtree's leaf level. Inside a tile the triangles are already in path-id order
// (subtree.h: triangle i is the tile's path followed by the base-4 digits of i), so one pass over
// them adds each vertex's inner leaves in the right order. What a tile lacks are the leaves of its
// neighbours around its border vertices:
//
// - A border vertex that is not a tile corner has 3 leaves in the tile and 3 in the edge neighbour
//   Q (same level). Q's leaves all come before or all after the tile's (the packed form lists a
//   node's descendants contiguously), so Q's 3 are added before the tile's own triangles when
//   Q.id() < P.id(), and after otherwise. They are the two leaves of Q along the shared edge on
//   either side of the vertex and the one between them touching the edge at the vertex only. All
//   their corners are border vertices (which the tile has, bit for bit) or vertices of Q's row next
//   to the edge, which we get by descending Q only along the shared edge.
// - A tile corner may touch several tiles (6 leaves, 3 at the tetrahedron's vertices, where the
//   root's faces meet): we walk around it at leaf level with the neighbour rules, crossing the
//   leaf edges that meet at it, and sort the leaves we meet by path id.
//
// Every vertex of a neighbour is computed with the same midpoint function, level and key as
// ComputeNodeCorners, so it is bit-identical to the one any tile holding it generates, and so are
// the face normals and their sums. Cost O(level + size): one pass over the triangles, 2 midpoints
// per node along each border (about 6 * 2^depth), and some 20 O(level) corner walks.
//
// Measured ad hoc (Release, one core of the shared 2-core VM, allocator warm so that no page faults
// are counted; depth 8, 65,536 triangles): GenerateSubtree 0.24 ms, ComputeVertexNormals 0.28 ms
// (1.15x): the triangle pass ~60 %, normalising ~22 %, borders and corners ~10 %. Small tiles pay
// the fixed O(level) corner walks: at depth 5, 8-19 us (levels 1-22) against 4 us of generation.
#include "planet/generator/normals.h"

#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "planet/generator/path.h"
#include "planet/generator/vertex.h"

namespace planet::generator {
namespace {

// The unnormalised outward normal (b - a) x (c - a) of a triangle with corners (a, b, c).
Normal FaceNormal(const Vertex& a, const Vertex& b, const Vertex& c) {
  const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
  const double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
  return {uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx};
}

void Accumulate(Normal& sum, const Normal& n) {
  sum[0] += n[0];
  sum[1] += n[1];
  sum[2] += n[2];
}

// The normalised sum, given its length and 1 / length. A zero (or non-finite) sum falls back to
// the vertex's radial direction, and a vertex at the very centre (radius 0: extreme parameters
// only) to +z.
Normal Normalised(const Normal& sum, double length, double inverse, const Vertex& v) {
  if (length > 0 && std::isfinite(length))
    return {sum[0] * inverse, sum[1] * inverse, sum[2] * inverse};
  const double radius = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  if (radius > 0 && std::isfinite(radius)) return {v.x / radius, v.y / radius, v.z / radius};
  return {0, 0, 1};
}

double SquaredLength(const Normal& n) { return n[0] * n[0] + n[1] * n[1] + n[2] * n[2]; }

// Normalises every sum in place: one square root, one division and three products each. Both
// operations queue on one divider, the bottleneck of this pass, so pairs of vertices go through
// SSE2's packed forms, which round exactly like the scalar ones (IEEE 754) at twice the rate.
void NormaliseAll(std::vector<Normal>& sums, const std::vector<Vertex>& vertices) {
  size_t i = 0;
#if defined(__SSE2__)
  for (; i + 2 <= sums.size(); i += 2) {
    const __m128d length =
        _mm_sqrt_pd(_mm_set_pd(SquaredLength(sums[i + 1]), SquaredLength(sums[i])));
    const __m128d inverse = _mm_div_pd(_mm_set1_pd(1.0), length);
    alignas(16) double l[2], v[2];
    _mm_store_pd(l, length);
    _mm_store_pd(v, inverse);
    sums[i] = Normalised(sums[i], l[0], v[0], vertices[i]);
    sums[i + 1] = Normalised(sums[i + 1], l[1], v[1], vertices[i + 1]);
  }
#endif
  for (; i < sums.size(); ++i) {
    const double length = std::sqrt(SquaredLength(sums[i]));
    sums[i] = Normalised(sums[i], length, 1.0 / length, vertices[i]);
  }
}

// The tile's own triangles, in index (= path-id) order. Four consecutive triangles are the
// children L, T, C, R of one node (a, b, c): L = (ca, bc, c), T = (a, ab, ca), C = (bc, ca, ab),
// R = (ab, b, bc). Taking them together loads each of the 6 vertices and sums once instead of 12
// times; every sum still receives its faces in L, T, C, R order, so the bits are those of a plain
// triangle-by-triangle pass. (The root at depth 1 is excluded: its node's corners coincide.)
void AccumulateTriangles(const Subtree& subtree, std::vector<Normal>& sums) {
  const std::vector<Triangle>& t = subtree.triangles;
  const Vertex* v = subtree.vertices.data();
  Normal* out = sums.data();
  if (t.size() < 4 || (subtree.path.is_root() && subtree.depth < 2)) {
    for (const Triangle& tri : t) {
      const Normal face = FaceNormal(v[tri[0]], v[tri[1]], v[tri[2]]);
      for (uint32_t i : tri) Accumulate(out[i], face);
    }
    return;
  }
  for (size_t g = 0; g < t.size(); g += 4) {
    const uint32_t ca = t[g][0], bc = t[g][1], c = t[g][2];
    const uint32_t a = t[g + 1][0], ab = t[g + 1][1], b = t[g + 3][1];
    assert(t[g + 1][2] == ca && t[g + 2] == (Triangle{bc, ca, ab}) && t[g + 3][0] == ab &&
           t[g + 3][2] == bc);
    const Normal fl = FaceNormal(v[ca], v[bc], v[c]);
    const Normal ft = FaceNormal(v[a], v[ab], v[ca]);
    const Normal fc = FaceNormal(v[bc], v[ca], v[ab]);
    const Normal fr = FaceNormal(v[ab], v[b], v[bc]);
    Accumulate(out[c], fl);
    Accumulate(out[a], ft);
    Accumulate(out[b], fr);
    Normal s = out[ab];  // T, C, R
    Accumulate(s, ft), Accumulate(s, fc), Accumulate(s, fr);
    out[ab] = s;
    s = out[bc];  // L, C, R
    Accumulate(s, fl), Accumulate(s, fc), Accumulate(s, fr);
    out[bc] = s;
    s = out[ca];  // L, T, C
    Accumulate(s, fl), Accumulate(s, ft), Accumulate(s, fc);
    out[ca] = s;
  }
}

// The corner indices (into a, b, c) of each edge's first and second end and of the opposite
// corner: bottom b->c, left c->a, right a->b.
constexpr int kEdgeFirst[3] = {1, 2, 0};
constexpr int kEdgeSecond[3] = {2, 0, 1};
constexpr int kOpposite[3] = {0, 1, 2};

// The 3 leaves of the edge neighbour Q around each border vertex (not the tile's corners), added
// to the tile's sums. Positions t = 0..n along the edge are counted from Q's first end; the tile
// traverses the same edge the other way. Up leaf t (t < n) has the edge from t to t + 1 and apex
// apex_[t] in Q's next row; down leaf t (0 < t < n) touches the edge at t only, between up leaves
// t - 1 and t.
class EdgeStrip {
 public:
  EdgeStrip(const Planet& planet, const Subtree& tile, Edge edge, std::vector<Normal>& sums)
      : planet_(planet),
        tile_(tile.vertices.data()),
        edge_(static_cast<int>(edge)),
        n_(uint32_t{1} << tile.depth),
        sums_(sums.data()),
        apex_(n_) {}

  void Add(Path q) {
    const NodeCorners c = ComputeNodeCorners(planet_, q);
    Descend(q.level(), c.key[kEdgeFirst[edge_]], c.key[kEdgeSecond[edge_]],
            c.vertex[kOpposite[edge_]], c.key[kOpposite[edge_]], 0, n_);
    for (uint32_t t = 1; t < n_; ++t) {
      const Normal before = UpLeaf(t - 1), after = UpLeaf(t), down = DownLeaf(t);
      // Their path-id order. The three are descendants of the children of the node whose edge
      // midpoint is t: bottom L (after), C, R (before); left L (before), T (after), C; right
      // T (before), C, R (after). The order is the same at every level, hence for every t.
      Normal& sum = sums_[TileIndex(t)];
      switch (static_cast<Edge>(edge_)) {
        case Edge::kBottom:
          Accumulate(sum, after), Accumulate(sum, down), Accumulate(sum, before);
          break;
        case Edge::kLeft:
          Accumulate(sum, before), Accumulate(sum, after), Accumulate(sum, down);
          break;
        case Edge::kRight:
          Accumulate(sum, before), Accumulate(sum, down), Accumulate(sum, after);
          break;
      }
    }
  }

 private:
  // The apexes of the up leaves of a node at `level` with edge ends p (position `start`) and q
  // (`start + length`) and opposite corner o. Its children along the edge are (p, pq, op) and
  // (pq, q, qo) in the same corner roles, whatever the edge (L/R, L/T or T/R), so only the
  // midpoints op and qo are new; p and q are the tile's border vertices.
  void Descend(int level, const LatticePoint& p, const LatticePoint& q, const Vertex& o,
               const LatticePoint& o_key, uint32_t start, uint32_t length) {
    if (length == 1) {
      apex_[start] = o;
      return;
    }
    const uint32_t half = length / 2;
    const LatticePoint pq = LatticeMidpoint(p, q);
    const LatticePoint op = LatticeMidpoint(o_key, p);
    const LatticePoint qo = LatticeMidpoint(q, o_key);
    Descend(level + 1, p, pq, DisplacedMidpoint(planet_, level, o, Border(start), op), op, start,
            half);
    Descend(level + 1, pq, q, DisplacedMidpoint(planet_, level, Border(start + length), o, qo), qo,
            start + half, half);
  }

  // The corners of an up leaf are ordered like its node's: (first end, second end, apex) put in
  // the roles kEdgeFirst, kEdgeSecond, kOpposite.
  Normal UpLeaf(uint32_t t) const {
    std::array<const Vertex*, 3> c;
    c[kEdgeFirst[edge_]] = &Border(t);
    c[kEdgeSecond[edge_]] = &Border(t + 1);
    c[kOpposite[edge_]] = &apex_[t];
    return FaceNormal(*c[0], *c[1], *c[2]);
  }

  // A down leaf is the corner leaf of the centre child (bc, ca, ab) of the node whose edge
  // midpoint is t; its other corners lie towards C's other corners, i.e. on the apexes of the
  // up leaves beside it: towards the edge's second end (apex t) or first end (apex t - 1).
  Normal DownLeaf(uint32_t t) const {
    const Vertex &v = Border(t), &second = apex_[t], &first = apex_[t - 1];
    switch (static_cast<Edge>(edge_)) {
      case Edge::kBottom:  // t is C's corner a; b = ca (second side), c = ab (first side)
        return FaceNormal(v, second, first);
      case Edge::kLeft:  // t is C's corner b; a = bc (first side), c = ab (second side)
        return FaceNormal(first, v, second);
      case Edge::kRight:  // t is C's corner c; a = bc (second side), b = ca (first side)
        return FaceNormal(second, first, v);
    }
    return {0, 0, 0};
  }

  // The tile's vertex at position t of Q's edge.
  size_t TileIndex(uint32_t t) const {
    switch (static_cast<Edge>(edge_)) {
      case Edge::kBottom:  // the tile's row n, from c (t = 0 in Q) to b
        return LatticeIndex(n_, t);
      case Edge::kLeft:  // the tile's column 0, from a to c
        return LatticeIndex(t, 0);
      case Edge::kRight:  // the tile's diagonal, from b to a
        return LatticeIndex(n_ - t, n_ - t);
    }
    return 0;
  }
  const Vertex& Border(uint32_t t) const { return tile_[TileIndex(t)]; }

  const Planet& planet_;
  const Vertex* tile_;
  int edge_;
  uint32_t n_;
  Normal* sums_;
  std::vector<Vertex> apex_;
};

// The edges of a node that meet at corner a, b or c.
constexpr Edge kCornerEdges[3][2] = {
    {Edge::kRight, Edge::kLeft}, {Edge::kRight, Edge::kBottom}, {Edge::kBottom, Edge::kLeft}};

int CornerIndex(const NodeCorners& corners, const LatticePoint& key) {
  for (int i = 0; i < 3; ++i) {
    if (corners.key[i] == key) return i;
  }
  return -1;
}

struct LeafFace {
  uint64_t id;
  Normal face;
};

// The sum of the face normals of every leaf around vertex `key`, a corner of leaf `start`, in
// path-id order. Walks around the vertex: from each leaf, cross the edge at the vertex that it
// was not entered by, until back at `start`.
Normal SumAroundVertex(const Planet& planet, Path start, const LatticePoint& key) {
  std::array<LeafFace, 6> leaves;  // 6 around a vertex, 3 at the tetrahedron's vertices
  int count = 0;
  Path leaf = start;
  NodeCorners corners = ComputeNodeCorners(planet, leaf);
  int corner = CornerIndex(corners, key);
  assert(corner >= 0);
  Edge cross = kCornerEdges[corner][0];
  for (;;) {
    assert(count < 6);
    const auto& v = corners.vertex;
    leaves[count++] = {leaf.id(), FaceNormal(v[0], v[1], v[2])};
    leaf = leaf.neighbour(cross);  // the neighbour's edge of the same name is the shared one
    if (leaf == start) break;
    corners = ComputeNodeCorners(planet, leaf);
    corner = CornerIndex(corners, key);
    assert(corner >= 0);
    const Edge* edges = kCornerEdges[corner];
    cross = edges[0] == cross ? edges[1] : edges[0];
  }
  // Insertion sort: at most 6 entries.
  for (int i = 1; i < count; ++i) {
    for (int j = i; j > 0 && leaves[j - 1].id > leaves[j].id; --j)
      std::swap(leaves[j - 1], leaves[j]);
  }
  Normal sum{0, 0, 0};
  for (int i = 0; i < count; ++i) Accumulate(sum, leaves[i].face);
  return sum;
}

}  // namespace

std::vector<Normal> ComputeVertexNormals(const Planet& planet, const Subtree& subtree) {
  std::vector<Normal> sums(subtree.vertices.size(), Normal{0, 0, 0});
  const Path path = subtree.path;
  if (path.is_root()) {
    // The whole planet is closed, and its triangles are in path-id order too.
    AccumulateTriangles(subtree, sums);
  } else {
    const int depth = subtree.depth;
    const uint32_t n = uint32_t{1} << depth;
    assert(sums.size() == LatticeIndex(n, n) + 1);
    constexpr Edge kEdges[3] = {Edge::kBottom, Edge::kLeft, Edge::kRight};
    if (depth > 0) {  // at depth 0 every vertex is a corner
      for (Edge e : kEdges) {
        const Path q = path.neighbour(e);
        if (q.id() < path.id()) EdgeStrip(planet, subtree, e, sums).Add(q);
      }
    }
    AccumulateTriangles(subtree, sums);
    if (depth > 0) {
      for (Edge e : kEdges) {
        const Path q = path.neighbour(e);
        if (q.id() > path.id()) EdgeStrip(planet, subtree, e, sums).Add(q);
      }
    }
    // The corners: a (vertex 0) in leaf P T..T, b (last) in P R..R, c (row n, column 0) in
    // P L..L.
    const NodeCorners corners = ComputeNodeCorners(planet, path);
    constexpr Child kCornerChild[3] = {Child::kTop, Child::kRight, Child::kLeft};
    const size_t kCornerIndex[3] = {0, LatticeIndex(n, n), LatticeIndex(n, 0)};
    for (int i = 0; i < 3; ++i) {
      Path leaf = path;
      for (int j = 0; j < depth; ++j) leaf = leaf.child(kCornerChild[i]);
      sums[kCornerIndex[i]] = SumAroundVertex(planet, leaf, corners.key[i]);
    }
  }
  NormaliseAll(sums, subtree.vertices);
  return sums;
}

}  // namespace planet::generator
