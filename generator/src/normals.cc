// TEMPORARY: in-tile normals only (border vertices are not yet continuous). Being replaced.
#include "planet/generator/normals.h"

#include <cmath>

namespace planet::generator {

std::vector<Normal> ComputeVertexNormals(const Planet&, const Subtree& subtree) {
  std::vector<Normal> normals(subtree.vertices.size(), Normal{0, 0, 0});
  for (const Triangle& t : subtree.triangles) {
    const Vertex &a = subtree.vertices[t[0]], &b = subtree.vertices[t[1]],
                 &c = subtree.vertices[t[2]];
    const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
    const double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
    const Normal n{uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx};
    for (uint32_t i : t)
      for (int k = 0; k < 3; ++k) normals[i][k] += n[k];
  }
  for (Normal& n : normals) {
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (double& x : n) x /= len;
  }
  return normals;
}

}  // namespace planet::generator
