// Whole-planet statistics. Everything here is a measurement of a generated mesh; nothing feeds
// back into generation.
#include "planet/generator/stats.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "planet/generator/vertex.h"

namespace planet::generator {
namespace {

using Vec3 = std::array<double, 3>;

double TriangleArea(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 u = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const Vec3 v = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double x = u[1] * v[2] - u[2] * v[1];
  const double y = u[2] * v[0] - u[0] * v[2];
  const double z = u[0] * v[1] - u[1] * v[0];
  return 0.5 * std::sqrt(x * x + y * y + z * z);
}

Vec3 Position(const Vertex& v) { return {v.x, v.y, v.z}; }

struct AreaRange {
  double min = std::numeric_limits<double>::infinity();
  double max = 0;
  void Add(double area) {
    min = std::min(min, area);
    max = std::max(max, area);
  }
  double ratio() const { return max / min; }
};

// The plain geodesic subdivision: every new vertex the normalised midpoint of its edge. Recursing
// depth-first keeps nothing but the current path in memory.
void GeodesicLeafAreas(const Vec3& a, const Vec3& b, const Vec3& c, int levels, AreaRange& range) {
  if (levels == 0) {
    range.Add(TriangleArea(a, b, c));
    return;
  }
  auto mid = [](const Vec3& p, const Vec3& q) {
    const Vec3 s = {p[0] + q[0], p[1] + q[1], p[2] + q[2]};
    const double inv = 1 / std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    return Vec3{s[0] * inv, s[1] * inv, s[2] * inv};
  };
  const Vec3 ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
  GeodesicLeafAreas(ca, bc, c, levels - 1, range);
  GeodesicLeafAreas(a, ab, ca, levels - 1, range);
  GeodesicLeafAreas(bc, ca, ab, levels - 1, range);
  GeodesicLeafAreas(ab, b, bc, levels - 1, range);
}

// Largest over smallest leaf area of the undisplaced subdivision with leaves at `level`. The four
// faces are congruent under the tetrahedron's rotations and the subdivision commutes with them,
// so one face (C = b, c, d) has the same areas as the whole planet, up to rounding.
double GeodesicAreaRatio(int level) {
  AreaRange range;
  GeodesicLeafAreas(Position(TetrahedronVertex(1)), Position(TetrahedronVertex(2)),
                    Position(TetrahedronVertex(3)), level - 1, range);
  return range.ratio();
}

struct Sample {
  double height = 0;
  double area = 0;
};

// A third of each triangle's flat area to each of its vertices; also the triangles' area range.
std::vector<Sample> VertexAreas(const Subtree& mesh, AreaRange& triangle_areas) {
  const std::vector<Vertex>& vertices = mesh.vertices;
  std::vector<Sample> samples(vertices.size());
  for (size_t i = 0; i < vertices.size(); ++i) samples[i].height = vertices[i].height;
  for (const Triangle& t : mesh.triangles) {
    const double area =
        TriangleArea(Position(vertices[t[0]]), Position(vertices[t[1]]), Position(vertices[t[2]]));
    triangle_areas.Add(area);
    for (uint32_t v : t) samples[v].area += area / 3;
  }
  return samples;
}

// The lowest height h with area(height <= h) >= fraction * total (0 < fraction < 1), by weighted
// quickselect: O(V) expected instead of a full sort (3x faster at level 12). Reorders `samples`.
double LowerWeightedQuantile(std::vector<Sample>& samples, double fraction) {
  double total = 0;
  for (const Sample& s : samples) total += s.area;
  double target = fraction * total;
  auto sum = [](auto first, auto last) {
    double area = 0;
    for (; first != last; ++first) area += first->area;
    return area;
  };
  auto first = samples.begin(), last = samples.end();
  while (true) {
    // Split the range at its median height into below / equal / above (equal heights do occur,
    // e.g. the four tetrahedron vertices), then keep the part that holds the answer.
    const auto mid = first + (last - first) / 2;
    std::nth_element(first, mid, last,
                     [](const Sample& p, const Sample& q) { return p.height < q.height; });
    const double pivot = mid->height;
    const auto below_end =
        std::partition(first, mid, [pivot](const Sample& p) { return p.height < pivot; });
    const auto above_begin =
        std::partition(mid + 1, last, [pivot](const Sample& p) { return p.height == pivot; });
    const double below = sum(first, below_end);
    if (below >= target && below_end != first) {
      last = below_end;
      continue;
    }
    const double through = below + sum(below_end, above_begin);
    // Rounding in the partial sums could leave a sliver of target past the last sample.
    if (through >= target || above_begin == last) return pivot;
    target -= through;
    first = above_begin;
  }
}

}  // namespace

double SeaLevel(const Subtree& mesh, double water_fraction) {
  if (std::isnan(water_fraction) || mesh.vertices.empty()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  // The ends by definition, free of any rounding in the area sums.
  if (water_fraction <= 0 || water_fraction >= 1) {
    auto [lo, hi] =
        std::minmax_element(mesh.vertices.begin(), mesh.vertices.end(),
                            [](const Vertex& p, const Vertex& q) { return p.height < q.height; });
    return water_fraction <= 0 ? lo->height : hi->height;
  }
  AreaRange unused;
  std::vector<Sample> samples = VertexAreas(mesh, unused);
  return LowerWeightedQuantile(samples, water_fraction);
}

StatusOr<PlanetStats> ComputePlanetStats(const Planet& planet, int level, double water_fraction) {
  if (level < 1 || level > kMaxSubtreeDepth) {
    return Status::OutOfRange("level must be between 1 and " + std::to_string(kMaxSubtreeDepth));
  }
  if (!(water_fraction >= 0 && water_fraction <= 1)) {  // also rejects NaN
    return Status::InvalidArgument("water fraction must be in [0, 1]");
  }
  StatusOr<Subtree> generated = GenerateSubtree(planet, Path(), level);
  if (!generated.ok()) return generated.status();
  const Subtree& mesh = *generated;

  PlanetStats stats;
  stats.level = level;
  stats.vertices = mesh.vertices.size();
  stats.triangles = mesh.triangles.size();
  stats.water_fraction = water_fraction;
  stats.min_height = std::numeric_limits<double>::infinity();
  stats.max_height = -std::numeric_limits<double>::infinity();
  for (const Vertex& v : mesh.vertices) {
    stats.min_height = std::min(stats.min_height, v.height);
    stats.max_height = std::max(stats.max_height, v.height);
  }
  // One pass over the triangles serves both the area ratio and the sea level.
  AreaRange areas;
  std::vector<Sample> samples = VertexAreas(mesh, areas);
  stats.area_ratio = areas.ratio();
  stats.geodesic_area_ratio = GeodesicAreaRatio(level);
  if (water_fraction <= 0) {
    stats.sea_level = stats.min_height;
  } else if (water_fraction >= 1) {
    stats.sea_level = stats.max_height;
  } else {
    stats.sea_level = LowerWeightedQuantile(samples, water_fraction);
  }
  return stats;
}

}  // namespace planet::generator
