// NodeUnder: the descent of locate.h, computing each level's midpoints once (DisplacedMidpoint,
// so the corners are the generator's own bits).
#include "planet/generator/locate.h"

#include <algorithm>
#include <cmath>

#include "planet/generator/vertex.h"

namespace planet::generator {
namespace {

using Vec3 = std::array<double, 3>;

struct Corner {
  Vertex v;
  LatticePoint key;
};
using Corners = std::array<Corner, 3>;

Vec3 Cross(const Vec3& p, const Vec3& q) {
  return {p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]};
}
double Dot(const Vec3& p, const Vec3& q) { return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]; }
Vec3 At(const Vertex& v) { return {v.x, v.y, v.z}; }

// How far inside the spherical triangle abc (counter-clockwise from outside) direction d is: the
// smallest of the three normalised great-circle sign tests, positive inside.
double Inside(const Corners& t, const Vec3& d) {
  double inside = INFINITY;
  for (int i = 0; i < 3; ++i) {
    const Vec3 n = Cross(At(t[i].v), At(t[(i + 1) % 3].v));
    inside = std::min(inside, Dot(n, d) / std::sqrt(Dot(n, n)));
  }
  return inside;
}

// The index of the candidate that holds d best.
template <size_t N>
int Best(const std::array<Corners, N>& candidates, const Vec3& d) {
  int best = 0;
  double inside = Inside(candidates[0], d);
  for (int i = 1; i < static_cast<int>(N); ++i) {
    if (const double x = Inside(candidates[i], d); x > inside) inside = x, best = i;
  }
  return best;
}

}  // namespace

Path NodeUnder(const Planet& planet, const std::array<double, 3>& direction, int level) {
  // The faces L, T, C, R (docs/generation.md §3).
  static constexpr int kFaces[4][3] = {{2, 1, 0}, {0, 3, 2}, {1, 2, 3}, {3, 0, 1}};
  std::array<Corners, 4> faces;
  for (int f = 0; f < 4; ++f) {
    for (int i = 0; i < 3; ++i) {
      faces[f][i] = {TetrahedronVertex(kFaces[f][i]), TetrahedronLatticePoint(kFaces[f][i])};
    }
  }
  int pick = Best(faces, direction);
  Path path = Path().child(static_cast<Child>(pick));
  Corners t = faces[pick];
  for (int k = 1; k < level; ++k) {
    auto mid = [&](const Corner& p, const Corner& q) {
      const LatticePoint key = LatticeMidpoint(p.key, q.key);
      return Corner{DisplacedMidpoint(planet, k, p.v, q.v, key), key};
    };
    const Corner ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
    const std::array<Corners, 4> children = {Corners{ca, bc, t[2]}, Corners{t[0], ab, ca},
                                             Corners{bc, ca, ab}, Corners{ab, t[1], bc}};
    pick = Best(children, direction);
    path = path.child(static_cast<Child>(pick));
    t = children[pick];
  }
  return path;
}

}  // namespace planet::generator
