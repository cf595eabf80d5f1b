// The Fractal Planet algorithm as the paper states it:
//
//   J. M. Willemse and K. A. Hawick, "Generation and Rendering of Fractal Terrains on Approximated
//   Spherical Surfaces", Massey University, 2013 (the "Fractal Planet" paper).
//
// implemented literally: Algorithm 1 (new TriangleQuadTree: the root is the tetrahedron's net),
// Algorithm 2 (subdivideTree: N breadth-first passes over the tree, each subdividing every leaf),
// Algorithm 3 (subdivideNode: find the three neighbours by the three-adjacency rules of Table 3,
// reuse the edge vertices they already created, create the others) and Algorithm 4
// (fractalDisplace), with the tetrahedron of Tables 1 and 2.
//
// Where the paper leaves room, this file reads it as follows (each place is marked "Paper:"):
//   - N: Build(planet, N) runs Algorithm 2's loop N times after Algorithm 1 has made the faces
//     (level 1), so the leaves are at level N + 1: the paper's Fig. 9, "11 levels of subdivision",
//     has 4^12 = 16.8 M triangles.
//   - Δh: every node's Δh is its parent's Δh × R and the root's is V (Algorithm 1). The product
//     depends on the level only, so it is read from Planet::delta_height(level), which is that
//     very chain of products, instead of being stored in each node.
//   - rand(): Algorithm 4 draws displace from rand() / RAND_MAX. Here the uniform draw is the
//     keyed hash of the new vertex's lattice point (VertexHash, docs/generation.md): the same draw
//     whoever creates the vertex and in whatever order, which is what makes the tree bit-identical
//     to GenerateSubtree. The draw lies in [0, 1) rather than the paper's [0, 1].
//   - "ab ⇐ ab": in the text extraction the line after ab ⇐ Vertex(x, y, z) reads "ab ⇐ ab"; it
//     is the normalisation ab ⇐ ab / ‖ab‖ (the hat is lost), so that fractalDisplace's
//     {x, y, z} × (displace + 1) puts the vertex at radius 1 + offset + displace. The offset
//     (‖a‖ + ‖b‖) / 2 - 1 is the mean of the endpoints' stored heights. DisplacedMidpoint does the
//     normalisation and the scaling in one step with the exact operations of the direct generator.
//   - node → ab ⇐ ab: the extracted text has this assignment inside "if ab ≡ NULL". We assign it
//     in both cases; it changes nothing (an edge has exactly two nodes, and the second to be
//     subdivided is never asked for its midpoint), but every internal node then holds its three
//     subdivision vertices, as §4.1 describes.
//   - The root's subdivision vertices ab = d, bc = b, ca = c are given (Algorithm 1), not
//     displaced, and the root is never passed to subdivideNode.
//   - Paths: the paper's nodes know their path from their parent pointer and child type. Here the
//     breadth-first queue carries each node's Path beside it (extended by one letter per push),
//     which saves a parent pointer per node; Path::neighbour applies Table 3 to it.
//   - Sharing: §4.1 says a vertex is shared by six triangles, "five at the four vertices of the
//     initial polyhedron". Five is the icosahedron's count; on the tetrahedron three faces meet at
//     each corner, so those four vertices are shared by three leaves (tested).
#include "planet/generator/pointer_tree.h"

#include <algorithm>
#include <cassert>
#include <cstdint>
#include <deque>
#include <limits>
#include <memory>
#include <new>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include "planet/generator/path.h"
#include "planet/generator/vertex.h"

namespace planet::generator {
namespace {

// A vertex object: created once on the heap (in the tree's arena) and referenced by pointer from
// every node that has it as a corner or as a subdivision vertex.
struct TreeVertex {
  Vertex value;
  LatticePoint key;  // the canonical key (vertex.h): its hash is the vertex's random draw
  uint32_t id = 0;   // creation order; lets ToSubtree number the objects without a hash map
};

constexpr uint32_t kNoChildren = std::numeric_limits<uint32_t>::max();

// A triangle node of the quad-tree (Algorithm 1's N.B.): three major vertices, three subdivision
// vertices (null for leaves) and the children. The four children are created together, so they
// are stored consecutively and the node keeps the index of L only (T, C, R follow). 56 bytes.
struct Node {
  TreeVertex* a = nullptr;
  TreeVertex* b = nullptr;
  TreeVertex* c = nullptr;
  TreeVertex* ab = nullptr;
  TreeVertex* bc = nullptr;
  TreeVertex* ca = nullptr;
  uint32_t children = kNoChildren;  // index of L in the node arena
};
static_assert(sizeof(void*) != 8 || sizeof(Node) == 56, "keep nodes compact: level 12 has 22 M");

// 1 + 4 + ... + 4^levels: every node of a tree whose leaves are at `levels`.
size_t NodeCount(int levels) { return ((size_t{1} << (2 * levels + 2)) - 1) / 3; }

}  // namespace

struct PointerTree::Impl {
  int levels = 0;
  std::deque<TreeVertex> vertices;  // a deque never moves its elements: the pointers stay valid
  std::vector<Node> nodes;          // nodes[0] is the root; children are indices into it

  TreeVertex* NewVertex(const Vertex& value, const LatticePoint& key) {
    TreeVertex& v = vertices.emplace_back();
    v.value = value;
    v.key = key;
    v.id = static_cast<uint32_t>(vertices.size() - 1);
    return &v;
  }

  // Appends a node; returns its index. (The arena is a vector: hold indices, not references,
  // across calls.)
  uint32_t NewNode(TreeVertex* a, TreeVertex* b, TreeVertex* c) {
    nodes.push_back(Node{a, b, c, nullptr, nullptr, nullptr, kNoChildren});
    return static_cast<uint32_t>(nodes.size() - 1);
  }

  // The Node(node, TYPE, a, b, c) constructor for all four children at once.
  void NewChildren(uint32_t parent, TreeVertex* const (&corners)[4][3]) {
    const uint32_t first = static_cast<uint32_t>(nodes.size());
    for (const auto& child : corners) NewNode(child[0], child[1], child[2]);
    nodes[parent].children = first;
  }

  // getNode(path): the node reached from the root by following the path's letters.
  const Node& GetNode(Path path) const {
    uint32_t index = 0;
    for (int i = 0; i < path.level(); ++i) {
      assert(nodes[index].children != kNoChildren);
      index = nodes[index].children + static_cast<uint32_t>(path.child_at(i));
    }
    return nodes[index];
  }

  void NewTriangleQuadTree(const Planet& planet, int n);
  void SubdivideTree(const Planet& planet, int n);
  void SubdivideNode(const Planet& planet, uint32_t index, Path path);
};

// Algorithm 1. The tetrahedron's vertices a, b, c, d (Table 2) are the first four objects.
void PointerTree::Impl::NewTriangleQuadTree(const Planet& planet, int n) {
  TreeVertex* tetra[4];
  for (int i = 0; i < 4; ++i)
    tetra[i] = NewVertex(TetrahedronVertex(i), TetrahedronLatticePoint(i));
  TreeVertex* const a = tetra[0];
  TreeVertex* const b = tetra[1];
  TreeVertex* const c = tetra[2];
  TreeVertex* const d = tetra[3];

  // root → (a, b, c) ⇐ tetra → (a, a, a): the net's three corners are one vertex object.
  const uint32_t root = NewNode(a, a, a);
  // Paper: the root's subdivision vertices are given, not computed: ab = d, bc = b, ca = c.
  nodes[root].ab = d;
  nodes[root].bc = b;
  nodes[root].ca = c;
  // Table 1. (These are also Algorithm 3's child rule applied to the root's six vertices.)
  NewChildren(root, {
                        {c, b, a},  // L
                        {a, d, c},  // T
                        {b, c, d},  // C
                        {d, a, b},  // R
                    });
  // root → {L, T, C, R} → Δh ⇐ root → Δh × R: planet.delta_height(1), used in SubdivideNode.
  SubdivideTree(planet, n);
}

// Algorithm 2: N passes; each traverses the tree breadth-first from the root's children and
// subdivides every leaf it reaches. Children created during a pass are not visited by it (a leaf
// is popped before it is subdivided), so each pass adds exactly one level.
void PointerTree::Impl::SubdivideTree(const Planet& planet, int n) {
  for (int i = 0; i < n; ++i) {
    std::queue<std::pair<uint32_t, Path>> q;
    const uint32_t root_children = nodes[0].children;
    for (uint32_t k = 0; k < 4; ++k)
      q.push({root_children + k, Path().child(static_cast<Child>(k))});
    while (!q.empty()) {
      const auto [t, path] = q.front();
      q.pop();
      if (const uint32_t children = nodes[t].children; children != kNoChildren) {
        for (uint32_t k = 0; k < 4; ++k) q.push({children + k, path.child(static_cast<Child>(k))});
      } else {
        SubdivideNode(planet, t, path);
      }
    }
  }
}

// Algorithm 3 (with Algorithm 4 inside DisplacedMidpoint).
void PointerTree::Impl::SubdivideNode(const Planet& planet, uint32_t index, Path path) {
  const Path path_bottom = path.bottom();
  const Path path_left = path.left();
  const Path path_right = path.right();
  const int level = path.level();  // Δh of this node: planet.delta_height(level)

  // Each shared edge's midpoint: the neighbour's if it already made it, else a new vertex at the
  // displaced midpoint. A node's right (a-b), bottom (b-c) and left (c-a) edges are shared with
  // the right, bottom and left neighbours' edges of the same name (path.h), hence their ab, bc, ca.
  auto midpoint = [&](TreeVertex* existing, const TreeVertex* p, const TreeVertex* q) {
    if (existing != nullptr) return existing;
    const LatticePoint key = LatticeMidpoint(p->key, q->key);
    return NewVertex(DisplacedMidpoint(planet, level, p->value, q->value, key), key);
  };
  Node& node = nodes[index];  // no node is added before the children below: the reference holds
  TreeVertex* const ab = midpoint(GetNode(path_right).ab, node.a, node.b);
  TreeVertex* const bc = midpoint(GetNode(path_bottom).bc, node.b, node.c);
  TreeVertex* const ca = midpoint(GetNode(path_left).ca, node.c, node.a);
  node.ab = ab;
  node.bc = bc;
  node.ca = ca;
  TreeVertex* const a = node.a;
  TreeVertex* const b = node.b;
  TreeVertex* const c = node.c;
  NewChildren(index, {
                         {ca, bc, c},   // L
                         {a, ab, ca},   // T
                         {bc, ca, ab},  // C
                         {ab, b, bc},   // R
                     });
}

PointerTree::PointerTree(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PointerTree::PointerTree(PointerTree&&) noexcept = default;
PointerTree& PointerTree::operator=(PointerTree&&) noexcept = default;
PointerTree::~PointerTree() = default;

StatusOr<PointerTree> PointerTree::Build(const Planet& planet, int subdivisions) {
  if (subdivisions < 0 || subdivisions > kMaxSubtreeDepth - 1) {
    return Status::OutOfRange("subdivisions must be between 0 and " +
                              std::to_string(kMaxSubtreeDepth - 1));
  }
  const int levels = subdivisions + 1;
  try {
    auto impl = std::make_unique<Impl>();
    impl->levels = levels;
    impl->nodes.reserve(NodeCount(levels));
    impl->NewTriangleQuadTree(planet, subdivisions);
    assert(impl->nodes.size() == NodeCount(levels));
    return PointerTree(std::move(impl));
  } catch (const std::bad_alloc&) {
    return Status::OutOfRange("not enough memory for a pointer tree of " +
                              std::to_string(subdivisions) + " subdivisions");
  }
}

int PointerTree::subdivisions() const { return impl_->levels - 1; }

int PointerTree::leaf_level() const { return impl_->levels; }

size_t PointerTree::vertex_count() const { return impl_->vertices.size(); }

namespace {

// A point of a face's triangular lattice (subtree.h): row r from corner a, column k from edge a-c.
struct LatticeCoord {
  uint32_t r, k;
};

LatticeCoord Mid(LatticeCoord p, LatticeCoord q) { return {(p.r + q.r) / 2, (p.k + q.k) / 2}; }

// Calls visit(leaf, a, b, c) for the leaves under `index` in quad-tree order (L, T, C, R, depth
// first), with the lattice coordinates of each leaf's corners.
template <typename Visit>
void VisitLeaves(const std::vector<Node>& nodes, uint32_t index, LatticeCoord a, LatticeCoord b,
                 LatticeCoord c, Visit& visit) {
  const Node& node = nodes[index];
  if (node.children == kNoChildren) {
    visit(node, a, b, c);
    return;
  }
  const LatticeCoord ab = Mid(a, b), bc = Mid(b, c), ca = Mid(c, a);
  VisitLeaves(nodes, node.children + 0, ca, bc, c, visit);   // L
  VisitLeaves(nodes, node.children + 1, a, ab, ca, visit);   // T
  VisitLeaves(nodes, node.children + 2, bc, ca, ab, visit);  // C
  VisitLeaves(nodes, node.children + 3, ab, b, bc, visit);   // R
}

size_t Index(LatticeCoord p) { return LatticeIndex(p.r, p.k); }

}  // namespace

// The mesh numbers the vertex objects themselves: leaves share a vertex index exactly when they
// share a vertex object. The order is GenerateSubtree's for the root (subtree.h): face by face,
// each face's lattice points in lattice order, an object listed when first met.
Subtree PointerTree::ToSubtree() const {
  const Impl& tree = *impl_;
  constexpr uint32_t kUnlisted = std::numeric_limits<uint32_t>::max();
  Subtree out;
  out.path = Path();
  out.depth = tree.levels;
  out.vertices.reserve(tree.vertices.size());
  out.triangles.reserve(SubtreeTriangleCount(tree.levels));
  std::vector<uint32_t> mesh_index(tree.vertices.size(), kUnlisted);
  auto list = [&](const TreeVertex* v) {
    if (mesh_index[v->id] == kUnlisted) {
      mesh_index[v->id] = static_cast<uint32_t>(out.vertices.size());
      out.vertices.push_back(v->value);
    }
    return mesh_index[v->id];
  };

  const uint32_t n = uint32_t{1} << (tree.levels - 1);  // each face's lattice: 2^(levels-1)
  const LatticeCoord corner_a{0, 0}, corner_b{n, n}, corner_c{n, 0};
  std::vector<const TreeVertex*> lattice(LatticeIndex(n, n) + 1);
  for (uint32_t face = 0; face < 4; ++face) {
    const uint32_t face_node = tree.nodes[0].children + face;
    std::fill(lattice.begin(), lattice.end(), nullptr);
    auto place = [&](const Node& leaf, LatticeCoord a, LatticeCoord b, LatticeCoord c) {
      lattice[Index(a)] = leaf.a;
      lattice[Index(b)] = leaf.b;
      lattice[Index(c)] = leaf.c;
    };
    VisitLeaves(tree.nodes, face_node, corner_a, corner_b, corner_c, place);
    for (const TreeVertex* v : lattice) {
      assert(v != nullptr);
      list(v);
    }
    // A leaf corner that is not the object placed at its lattice point (a vertex made twice)
    // is listed here, after the face's lattice, so the mesh would show the duplicate.
    auto emit = [&](const Node& leaf, LatticeCoord, LatticeCoord, LatticeCoord) {
      out.triangles.push_back({list(leaf.a), list(leaf.b), list(leaf.c)});
    };
    VisitLeaves(tree.nodes, face_node, corner_a, corner_b, corner_c, emit);
  }
  return out;
}

}  // namespace planet::generator
