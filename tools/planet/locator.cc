#include "locator.h"

#include <algorithm>
#include <cassert>

namespace planet::tools {
namespace {

// Leaf offsets inside a node with 4^m leaves: LLL... is 0, TTT... (digit 1 repeated) is
// (4^m - 1) / 3 and RRR... (digit 3 repeated) is 4^m - 1.
size_t Leaves(int m) { return size_t{1} << (2 * m); }

}  // namespace

PlanetLocator::PlanetLocator(const generator::Subtree& mesh) : mesh_(mesh), depth_(mesh.depth) {
  assert(mesh.path.is_root() && mesh.depth >= 1);
  assert(mesh.triangles.size() == generator::SubtreeTriangleCount(mesh.depth));
  for (size_t face = 0; face < 4; ++face) {
    const Vec3 a = CornerA(1, face), b = CornerB(1, face), c = CornerC(1, face);
    face_edge_normals_[face] = {Normalize(Cross(a, b)), Normalize(Cross(b, c)),
                                Normalize(Cross(c, a))};
  }
}

Vec3 PlanetLocator::CornerA(int level, size_t index) const {
  const int m = depth_ - level;
  return At(mesh_.triangles[index * Leaves(m) + (Leaves(m) - 1) / 3][0]);
}

Vec3 PlanetLocator::CornerB(int level, size_t index) const {
  const int m = depth_ - level;
  return At(mesh_.triangles[index * Leaves(m) + Leaves(m) - 1][1]);
}

Vec3 PlanetLocator::CornerC(int level, size_t index) const {
  const int m = depth_ - level;
  return At(mesh_.triangles[index * Leaves(m)][2]);
}

LeafHit PlanetLocator::Locate(Vec3 p) const {
  // The four faces tile the sphere. Pick the one that contains p, or, for a direction on an edge
  // or lost to rounding between two faces, the one it is least outside of.
  size_t node = 0;
  double best = -2.0;
  for (size_t face = 0; face < 4; ++face) {
    const auto& n = face_edge_normals_[face];
    // Unit normals, so that the margins of different faces compare.
    const double margin = std::min({Dot(n[0], p), Dot(n[1], p), Dot(n[2], p)});
    if (margin > best) best = margin, node = face;
  }

  // Descend. Children (a, b, c order, counter-clockwise from outside): L = (ca, bc, c),
  // T = (a, ab, ca), C = (bc, ca, ab), R = (ab, b, bc). Inside the parent, T, L and R are each cut
  // off by one edge of C, so at most three sign tests decide.
  for (int level = 1; level < depth_; ++level) {
    const size_t top = 4 * node + 1;
    const Vec3 ab = CornerB(level + 1, top);
    const Vec3 ca = CornerC(level + 1, top);
    const Vec3 bc = CornerB(level + 1, 4 * node);  // corner b of L
    size_t child;
    if (Det(ab, ca, p) >= 0) {
      child = 1;  // T
    } else if (Det(ca, bc, p) >= 0) {
      child = 0;  // L
    } else if (Det(bc, ab, p) >= 0) {
      child = 3;  // R
    } else {
      child = 2;  // C
    }
    node = 4 * node + child;
  }

  // At the leaf, det(p, b, c) : det(p, c, a) : det(p, a, b) are the barycentric coordinates of
  // the point where the ray along p meets the plane of (a, b, c).
  const auto& corners = mesh_.triangles[node];
  const Vec3 a = At(corners[0]), b = At(corners[1]), c = At(corners[2]);
  LeafHit hit;
  hit.triangle = node;
  hit.weight = {std::max(0.0, Det(b, c, p)), std::max(0.0, Det(c, a, p)),
                std::max(0.0, Det(a, b, p))};
  const double sum = hit.weight[0] + hit.weight[1] + hit.weight[2];
  if (sum > 0) {
    for (double& w : hit.weight) w /= sum;
  } else {
    hit.weight = {1.0 / 3, 1.0 / 3, 1.0 / 3};
  }
  return hit;
}

}  // namespace planet::tools
