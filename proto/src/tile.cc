// Building a tile from the generator: subtree, continuous normals, facts and optional skirts.
#include "planet/proto/tile.h"

#include <algorithm>
#include <cmath>

#include "planet/generator/stats.h"
#include "planet/proto/quantization.h"

namespace planet::proto {
namespace {

using generator::LatticeIndex;
using generator::Vertex;

// The border of a non-root subtree in winding order a -> b -> c -> a (counter-clockwise seen
// from outside): the right edge a-b, the bottom edge b-c, the left edge c-a, 3n vertices.
std::vector<uint32_t> BorderLoop(int depth) {
  const uint32_t n = uint32_t{1} << depth;
  std::vector<uint32_t> loop;
  loop.reserve(3 * n);
  for (uint32_t i = 0; i < n; ++i) loop.push_back(static_cast<uint32_t>(LatticeIndex(i, i)));
  for (uint32_t i = 0; i < n; ++i) loop.push_back(static_cast<uint32_t>(LatticeIndex(n, n - i)));
  for (uint32_t i = 0; i < n; ++i) loop.push_back(static_cast<uint32_t>(LatticeIndex(n - i, 0)));
  return loop;
}

// A skirt vertex: the border vertex lowered radially by `drop`, same normal.
Vertex Lowered(const Vertex& v, double drop) {
  const double scale = (1.0 + (v.height - drop)) / (1.0 + v.height);
  return {v.x * scale, v.y * scale, v.z * scale, v.height - drop, v.morph_height - drop};
}

void AddSkirts(Tile& tile) {
  const std::vector<uint32_t> loop = BorderLoop(tile.facts.depth);
  const uint32_t first = static_cast<uint32_t>(tile.vertices.size());
  const double drop = tile.facts.geometric_error;
  for (uint32_t v : loop) {
    tile.vertices.push_back(Lowered(tile.vertices[v], drop));
    tile.normals.push_back(tile.normals[v]);
  }
  // Each border segment u -> w (tile on its left seen from outside) hangs a quad u, w, w', u'
  // whose two triangles face away from the tile.
  const uint32_t count = static_cast<uint32_t>(loop.size());
  for (uint32_t j = 0; j < count; ++j) {
    const uint32_t u = loop[j], w = loop[(j + 1) % count];
    const uint32_t u_low = first + j, w_low = first + (j + 1) % count;
    tile.triangles.push_back({u, u_low, w});
    tile.triangles.push_back({w, u_low, w_low});
  }
}

}  // namespace

StatusOr<PlanetInfo> MakePlanetInfo(const PlanetParams& params, double water_fraction) {
  auto planet = generator::Planet::Create(params);
  if (!planet.ok()) return planet.status();
  if (!std::isfinite(water_fraction) || water_fraction < 0 || water_fraction > 1) {
    return Status::InvalidArgument("water fraction must be in [0, 1]");
  }
  auto mesh = generator::GenerateSubtree(*planet, Path(), kPlanetInfoLeafLevel);
  if (!mesh.ok()) return mesh.status();
  PlanetInfo info;
  info.params = params;
  info.water_fraction = water_fraction;
  info.min_height = info.max_height = mesh->vertices[0].height;
  for (const Vertex& v : mesh->vertices) {
    info.min_height = std::min(info.min_height, v.height);
    info.max_height = std::max(info.max_height, v.height);
  }
  info.sea_level = generator::SeaLevel(*mesh, water_fraction);
  return info;
}

double LeafGeometricError(const generator::Planet& planet, int leaf_level) {
  // Below a leaf every vertex is its edge's mean height plus at most Δh(k)/2 per level k, so the
  // surface stays within the remaining series of the leaf's flat interpolation, radially.
  double series = 0, total = 0;
  for (int k = 1; k < Path::kMaxLevel; ++k) {
    total += planet.delta_height(k) * 0.5;
    if (k >= leaf_level) series += planet.delta_height(k) * 0.5;
  }
  // The sphere bulges over a flat leaf by r (1 - cos(θ/2)) <= r θ² / 8, θ its angular size: at
  // most the tetrahedron's edge angle (1.911 rad) halved per level, doubled here as a margin
  // for the stretching of the subdivision and of the displaced directions.
  const double theta = 2.0 * 1.9106332362490186 * std::ldexp(1.0, -(leaf_level - 1));
  const double bulge = (1.0 + total) * std::min(1.0, theta * theta / 8.0);
  return (series + bulge) * (1.0 + 1e-9);
}

StatusOr<Tile> BuildTile(const PlanetInfo& info, Path path, int depth, bool skirts) {
  auto planet = generator::Planet::Create(info.params);
  if (!planet.ok()) return planet.status();
  auto subtree = generator::GenerateSubtree(*planet, path, depth);
  if (!subtree.ok()) return subtree.status();

  Tile tile;
  TileFacts& facts = tile.facts;
  facts.planet = info;
  facts.path = path;
  facts.depth = depth;
  facts.skirts = skirts && !path.is_root();  // the whole planet is closed: no border to hide
  const int leaf_level = path.level() + depth;
  facts.geometric_error = LeafGeometricError(*planet, leaf_level);
  facts.position_step = PositionStep(leaf_level);

  tile.normals = generator::ComputeVertexNormals(*planet, *subtree);
  tile.vertices = std::move(subtree->vertices);
  tile.triangles = std::move(subtree->triangles);
  tile.skirt_vertex_begin = static_cast<uint32_t>(tile.vertices.size());
  tile.skirt_triangle_begin = static_cast<uint32_t>(tile.triangles.size());

  facts.min_height = facts.max_height = tile.vertices[0].height;
  for (const Vertex& v : tile.vertices) {
    facts.min_height = std::min(facts.min_height, v.height);
    facts.max_height = std::max(facts.max_height, v.height);
  }
  if (facts.skirts) AddSkirts(tile);

  // Bounding sphere: the centre of the vertices' bounding box, the farthest vertex's distance.
  std::array<double, 3> lo{tile.vertices[0].x, tile.vertices[0].y, tile.vertices[0].z}, hi = lo;
  for (const Vertex& v : tile.vertices) {
    const double p[3] = {v.x, v.y, v.z};
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], p[i]);
      hi[i] = std::max(hi[i], p[i]);
    }
  }
  for (int i = 0; i < 3; ++i) facts.center[i] = (lo[i] + hi[i]) * 0.5;
  double radius_squared = 0;
  for (const Vertex& v : tile.vertices) {
    const double dx = v.x - facts.center[0], dy = v.y - facts.center[1], dz = v.z - facts.center[2];
    radius_squared = std::max(radius_squared, dx * dx + dy * dy + dz * dz);
  }
  facts.radius = std::sqrt(radius_squared);
  return tile;
}

}  // namespace planet::proto
