#include "commands.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "planet/generator/bounds.h"
#include "planet/generator/path.h"
#include "planet/generator/stats.h"
#include "planet/generator/subtree.h"
#include "planet/proto/numbers.h"
#include "planet/proto/tile.h"
#include "png_writer.h"
#include "subtree_json.h"

namespace planet::tools {
namespace {

using generator::Path;
using generator::Planet;
using generator::Status;
using generator::StatusOr;
using Json = nlohmann::ordered_json;  // keeps the fields in the order written

constexpr int kMaxRenderSize = 16384;
constexpr int kMaxSamples = 8;

// Invalid UTF-8 (an output file name, say) is replaced rather than thrown on.
void PrintJson(const Json& json) {
  std::cout << json.dump(2, ' ', false, Json::error_handler_t::replace) << '\n' << std::flush;
}

Status CheckWater(double water) {
  // Written so that NaN fails too.
  if (!(water >= 0.0 && water <= 1.0)) return Status::InvalidArgument("water must be in [0, 1]");
  return Status::Ok();
}

static_assert(LeafLevel(kMaxLevel) == generator::kMaxSubtreeDepth);

Status CheckLevel(int level) {
  if (level < 0 || level > kMaxLevel) {
    return Status::OutOfRange("level (levels of subdivision) must be between 0 and " +
                              std::to_string(kMaxLevel));
  }
  return Status::Ok();
}

StatusOr<Path> ParsePath(const std::string& text) {
  StatusOr<Path> path = Path::FromString(text);
  if (!path.ok()) return Status(path.status().code(), "invalid path: " + path.status().message());
  return path;
}

// Timestamped progress lines on stderr, e.g. "planet: [1.2 s] rendering 40%".
class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet) {}
  void Say(const std::string& message) const {
    if (quiet_) return;
    std::fprintf(stderr, "planet: [%.1f s] %s\n", Seconds(), message.c_str());
  }
  // Reports the first row of every tenth of `total`.
  void Rows(int done, int total) {
    const int percent = static_cast<int>(int64_t{100} * done / total);
    if (percent / 10 > last_decile_) {
      last_decile_ = percent / 10;
      Say("rendering " + std::to_string(percent) + "%");
    }
  }
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  bool quiet_;
  int last_decile_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

std::string Fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

Status CheckRenderSettings(const RenderSettings& s) {
  if (s.size < 1 || s.size > kMaxRenderSize) {
    return Status::OutOfRange("size must be between 1 and " + std::to_string(kMaxRenderSize));
  }
  if (s.samples < 1 || s.samples > kMaxSamples) {
    return Status::OutOfRange("samples must be between 1 and " + std::to_string(kMaxSamples));
  }
  if (!(s.relief > 0.0 && s.relief <= 100.0)) {
    return Status::InvalidArgument("relief must be in (0, 100]");
  }
  if (!std::isfinite(s.lon_degrees)) return Status::InvalidArgument("lon must be finite");
  if (!(s.lat_degrees >= -90.0 && s.lat_degrees <= 90.0)) {
    return Status::InvalidArgument("lat must be in [-90, 90]");
  }
  return Status::Ok();
}

}  // namespace

void AddPlanetJson(Json& json, const generator::PlanetParams& params) {
  json["seed"] = params.seed;
  json["roughness"] = params.roughness;
  json["variance"] = params.variance;
  if (params.detail_level > 0) {
    json["detail_level"] = params.detail_level;
    json["detail_roughness"] = params.detail_roughness;
  }
}

int ReportError(const Status& status) {
  std::fprintf(stderr, "planet: error: %s\n", OneLine(status.message(), 300).c_str());
  return kExitError;
}

int RunStats(const StatsOptions& options) {
  StatusOr<Planet> planet = Planet::Create(options.planet);
  if (!planet.ok()) return ReportError(planet.status());
  if (Status s = CheckWater(options.water); !s.ok()) return ReportError(s);
  if (Status s = CheckLevel(options.level); !s.ok()) return ReportError(s);
  StatusOr<generator::PlanetStats> stats =
      generator::ComputePlanetStats(*planet, LeafLevel(options.level), options.water);
  if (!stats.ok()) return ReportError(stats.status());
  Json json;
  AddPlanetJson(json, options.planet);
  json["level"] = options.level;
  json["leaf_level"] = stats->level;
  json["vertices"] = stats->vertices;
  json["triangles"] = stats->triangles;
  json["min_height"] = stats->min_height;
  json["max_height"] = stats->max_height;
  json["sea_level"] = stats->sea_level;
  json["water_fraction"] = stats->water_fraction;
  json["area_ratio"] = stats->area_ratio;
  json["geodesic_area_ratio"] = stats->geodesic_area_ratio;
  PrintJson(json);
  return 0;
}

int RunNeighbors(const std::string& path_text) {
  StatusOr<Path> path = ParsePath(path_text);
  if (!path.ok()) return ReportError(path.status());
  if (path->is_root()) {
    return ReportError(Status::InvalidArgument(
        "the root (the empty path, the tetrahedron's net) has no neighbours"));
  }
  Json json;
  json["path"] = path->ToString();
  json["level"] = path->level();
  json["bottom"] = path->bottom().ToString();
  json["left"] = path->left().ToString();
  json["right"] = path->right().ToString();
  PrintJson(json);
  return 0;
}

int RunSubtree(const SubtreeOptions& options) {
  StatusOr<Planet> planet = Planet::Create(options.planet);
  if (!planet.ok()) return ReportError(planet.status());
  StatusOr<Path> path = ParsePath(options.path);
  if (!path.ok()) return ReportError(path.status());
  if (Status s = generator::ValidateSubtree(*path, options.depth); !s.ok()) return ReportError(s);
  StatusOr<generator::Subtree> subtree = generator::GenerateSubtree(*planet, *path, options.depth);
  if (!subtree.ok()) return ReportError(subtree.status());
  std::cout.flush();  // nothing else goes to stdout; the writer uses stdio directly
  if (!WriteSubtreeJson(*subtree, options.planet, stdout)) {
    return ReportError(Status::InvalidArgument("writing the JSON to stdout failed"));
  }
  return 0;
}

int RunBounds(const BoundsOptions& options) {
  StatusOr<Planet> planet = Planet::Create(options.planet);
  if (!planet.ok()) return ReportError(planet.status());
  Json nodes = Json::array();
  for (const std::string& text : options.paths) {
    StatusOr<Path> path = ParsePath(text);
    if (!path.ok()) return ReportError(path.status());
    const generator::NodeBounds b = generator::ComputeNodeBounds(*planet, *path);
    Json node;
    node["path"] = path->ToString();
    node["level"] = path->level();
    node["min_radius"] = b.min_radius;
    node["max_radius"] = b.max_radius;
    node["center"] = {b.center[0], b.center[1], b.center[2]};
    node["radius"] = b.radius;
    node["geometric_error"] = b.geometric_error;
    node["leaf_geometric_error"] = proto::LeafGeometricError(*planet, path->level());
    nodes.push_back(std::move(node));
  }
  Json json;
  json["nodes"] = std::move(nodes);
  PrintJson(json);
  return 0;
}

int RunRender(const RenderOptions& options) {
  StatusOr<Planet> planet = Planet::Create(options.planet);
  if (!planet.ok()) return ReportError(planet.status());
  if (Status s = CheckWater(options.water); !s.ok()) return ReportError(s);
  if (Status s = CheckLevel(options.level); !s.ok()) return ReportError(s);
  if (Status s = CheckRenderSettings(options.settings); !s.ok()) return ReportError(s);
  if (options.output.empty()) return ReportError(Status::InvalidArgument("output file is empty"));

  // Open the output first: an unwritable path should fail before a long render, not after.
  StatusOr<PngFile> png = PngFile::Open(options.output);
  if (!png.ok()) return ReportError(png.status());

  Progress progress(options.quiet);
  const int leaf_level = LeafLevel(options.level);
  progress.Say("generating " + std::to_string(options.level) + " levels of subdivision (" +
               std::to_string(generator::SubtreeTriangleCount(leaf_level)) + " triangles)");
  StatusOr<generator::Subtree> mesh = generator::GenerateSubtree(*planet, Path(), leaf_level);
  if (!mesh.ok()) return ReportError(mesh.status());
  progress.Say("computing the sea level");

  RenderSettings settings = options.settings;
  Elevation& e = settings.elevation;
  const auto [lowest, highest] = std::minmax_element(
      mesh->vertices.begin(), mesh->vertices.end(),
      [](const generator::Vertex& p, const generator::Vertex& q) { return p.height < q.height; });
  e.min_height = lowest->height;
  e.max_height = highest->height;
  e.sea_level = generator::SeaLevel(*mesh, options.water);
  progress.Say("sea level " + Fixed(e.sea_level, 5) + " for " + Fixed(100 * options.water, 3) +
               "% water (heights " + Fixed(e.min_height, 5) + " to " + Fixed(e.max_height, 5) +
               ")");

  const Image image =
      RenderPlanet(*mesh, settings, [&](int done, int total) { progress.Rows(done, total); });
  if (Status s = png->Write(image); !s.ok()) return ReportError(s);
  progress.Say("wrote " + OneLine(options.output, 120) + " (" + std::to_string(image.width) +
               " x " + std::to_string(image.height) + ")");

  Json json;
  json["output"] = options.output;
  json["view"] = settings.view == View::kGlobe ? "globe" : "map";
  json["width"] = image.width;
  json["height"] = image.height;
  AddPlanetJson(json, options.planet);
  json["level"] = options.level;
  json["leaf_level"] = leaf_level;
  json["water"] = options.water;
  json["sea_level"] = e.sea_level;
  json["min_height"] = e.min_height;
  json["max_height"] = e.max_height;
  PrintJson(json);
  return 0;
}

}  // namespace planet::tools
