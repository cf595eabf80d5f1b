// Slope statistics of leaf triangles (`planet slopes`): area-uniform sampling by point location
// with a descent from the faces, then the leaves of a small subtree under each sample.
#include "slopes.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "commands.h"
#include "planet/generator/subtree.h"
#include "planet/generator/surface.h"
#include "vec3.h"

namespace planet::tools {
namespace {

using generator::Path;
using generator::Planet;
using generator::Status;

constexpr int kMaxSamples = 100000;
constexpr int kSampleDepth = 4;  // leaves per sample: up to 4^4 = 256

// SplitMix64: a fixed, portable sequence (std's distributions differ between libraries).
uint64_t SplitMix(uint64_t& state) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
double Unit(uint64_t& state) { return static_cast<double>(SplitMix(state) >> 11) * 0x1.0p-53; }

// A direction uniform on the unit sphere (Archimedes: z uniform in [-1, 1]).
Vec3 UniformDirection(uint64_t& state) {
  const double z = 2 * Unit(state) - 1, phi = 2 * std::numbers::pi * Unit(state);
  const double r = std::sqrt(std::max(0.0, 1 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

struct Weighted {
  double slope_deg;
  double weight;
};

// The weighted quantile q of values sorted by slope: the smallest slope whose cumulative weight
// reaches q of the total.
double Quantile(const std::vector<Weighted>& sorted, double total, double q) {
  double cumulative = 0;
  for (const Weighted& w : sorted) {
    cumulative += w.weight;
    if (cumulative >= q * total) return w.slope_deg;
  }
  return sorted.empty() ? 0.0 : sorted.back().slope_deg;
}

LevelSlopes MeasureLevel(const Planet& planet, int level, int samples) {
  const int node_level = std::max(1, level - kSampleDepth);
  const int depth = level - node_level;
  uint64_t state = 0x5107e5ULL + static_cast<uint64_t>(level);  // one sequence per level
  std::vector<Weighted> leaves;
  double edge_sum = 0;
  size_t edge_count = 0;
  for (int s = 0; s < samples; ++s) {
    const Vec3 d = UniformDirection(state);
    // The leaf of node_level under d is the node whose subtree is sampled (SurfaceAt's descent).
    const Path node = generator::SurfaceAt(planet, {d.x, d.y, d.z}, node_level)->leaf;
    const generator::Subtree mesh = *generator::GenerateSubtree(planet, node, depth);
    const size_t first = leaves.size();
    double total = 0;
    for (const generator::Triangle& tri : mesh.triangles) {
      const Vec3 a = Position(mesh.vertices[tri[0]]), b = Position(mesh.vertices[tri[1]]),
                 c = Position(mesh.vertices[tri[2]]);
      const Vec3 normal = Cross(b - a, c - a);  // twice the area, outward
      const Vec3 up = Normalize(a + b + c);
      const double length = Length(normal);
      const double cosine = length > 0 ? std::clamp(Dot(normal, up) / length, -1.0, 1.0) : 1.0;
      const double horizontal_area = std::abs(Dot(normal, up)) * 0.5;
      leaves.push_back({std::acos(cosine) * 180 / std::numbers::pi, horizontal_area});
      total += horizontal_area;
      edge_sum += Length(b - a) + Length(c - b) + Length(a - c);
      edge_count += 3;
    }
    for (size_t i = first; i < leaves.size(); ++i) leaves[i].weight /= total > 0 ? total : 1;
  }
  std::sort(leaves.begin(), leaves.end(),
            [](const Weighted& p, const Weighted& q) { return p.slope_deg < q.slope_deg; });
  const double total = static_cast<double>(samples);
  LevelSlopes out;
  out.level = level;
  out.median_deg = Quantile(leaves, total, 0.5);
  out.p90_deg = Quantile(leaves, total, 0.9);
  out.p99_deg = Quantile(leaves, total, 0.99);
  out.mean_edge = edge_sum / static_cast<double>(edge_count);
  out.displacement_to_edge = planet.delta_height(level) / out.mean_edge;
  return out;
}

}  // namespace

Status ParseLevelRange(const std::string& text, int& first, int& last) {
  const size_t dash = text.find('-');
  auto first_level = ParseInt(text.substr(0, dash), "levels");
  if (!first_level.ok()) return first_level.status();
  auto last_level =
      dash == std::string::npos ? first_level : ParseInt(text.substr(dash + 1), "levels");
  if (!last_level.ok()) return last_level.status();
  if (*first_level < 1 || *last_level > Path::kMaxLevel || *first_level > *last_level) {
    return Status::OutOfRange("levels must be A-B with 1 <= A <= B <= 30");
  }
  first = *first_level;
  last = *last_level;
  return Status::Ok();
}

std::vector<LevelSlopes> MeasureSlopes(const Planet& planet, const SlopeOptions& options) {
  std::vector<LevelSlopes> levels;
  for (int level = options.first_level; level <= options.last_level; ++level) {
    levels.push_back(MeasureLevel(planet, level, options.samples));
  }
  return levels;
}

int RunSlopes(const SlopeOptions& options) {
  auto planet = Planet::Create(options.planet);
  if (!planet.ok()) return ReportError(planet.status());
  if (options.samples < 1 || options.samples > kMaxSamples) {
    return ReportError(
        Status::OutOfRange("samples must be between 1 and " + std::to_string(kMaxSamples)));
  }
  if (options.first_level < 1 || options.last_level > Path::kMaxLevel ||
      options.first_level > options.last_level) {
    return ReportError(Status::OutOfRange("levels must be A-B with 1 <= A <= B <= 30"));
  }
  nlohmann::ordered_json json;
  AddPlanetJson(json, options.planet);
  json["samples"] = options.samples;
  json["surface"] = "all";
  json["weighting"] = "horizontal area";
  json["levels"] = nlohmann::ordered_json::array();
  for (const LevelSlopes& l : MeasureSlopes(*planet, options)) {
    json["levels"].push_back({{"level", l.level},
                              {"median_deg", l.median_deg},
                              {"p90_deg", l.p90_deg},
                              {"p99_deg", l.p99_deg},
                              {"displacement_to_edge", l.displacement_to_edge},
                              {"mean_edge", l.mean_edge}});
  }
  std::cout << json.dump(2) << '\n' << std::flush;
  return 0;
}

}  // namespace planet::tools
