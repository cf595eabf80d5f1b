// The lattice graph: the whole-planet mesh's vertices with their rings of neighbours, read off
// the triangles. Each triangle (a, b, c), counter-clockwise from outside, says that around a the
// ring goes from b to c (around b from c to a, around c from a to b); chaining those steps from
// the smallest neighbour gives each ring in counter-clockwise order.
#include "planet/generator/lattice.h"

#include <string>

#include "planet/generator/subtree.h"

namespace planet::generator {
namespace {

// Up to six ring steps (from -> to) per vertex, filled as the triangles are read.
struct RingSteps {
  std::array<uint32_t, 6> from;
  std::array<uint32_t, 6> to;
  int count = 0;
  void Add(uint32_t f, uint32_t t) {
    if (count < 6) {
      from[count] = f;
      to[count] = t;
    }
    ++count;
  }
};

}  // namespace

StatusOr<Lattice> BuildLattice(const Planet& planet, int level) {
  if (level < 1 || level > kMaxLatticeLevel) {
    return Status::OutOfRange("lattice level must be between 1 and " +
                              std::to_string(kMaxLatticeLevel));
  }
  auto mesh = GenerateSubtree(planet, Path(), level);
  if (!mesh.ok()) return mesh.status();
  std::vector<RingSteps> rings(mesh->vertices.size());
  for (const Triangle& t : mesh->triangles) {
    rings[t[0]].Add(t[1], t[2]);
    rings[t[1]].Add(t[2], t[0]);
    rings[t[2]].Add(t[0], t[1]);
  }
  Lattice lattice;
  lattice.level = level;
  lattice.neighbours.resize(rings.size());
  for (size_t v = 0; v < rings.size(); ++v) {
    const RingSteps& ring = rings[v];
    std::array<uint32_t, 6>& out = lattice.neighbours[v];
    out.fill(kNoNeighbour);
    if (ring.count != 6 && ring.count != 3) {
      return Status::Internal("a lattice vertex is not surrounded by 3 or 6 triangles");
    }
    int first = 0;
    for (int i = 1; i < ring.count; ++i) {
      if (ring.from[i] < ring.from[first]) first = i;
    }
    uint32_t next = ring.from[first];
    for (int n = 0; n < ring.count; ++n) {
      out[n] = next;
      int step = -1;
      for (int i = 0; i < ring.count; ++i) {
        if (ring.from[i] == next) step = i;
      }
      if (step < 0) return Status::Internal("a lattice vertex's ring is not closed");
      next = ring.to[step];
    }
    if (next != out[0]) return Status::Internal("a lattice vertex's ring is not closed");
  }
  lattice.vertices = std::move(mesh->vertices);
  return lattice;
}

}  // namespace planet::generator
