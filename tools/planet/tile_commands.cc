// `planet export` and `planet decode`: the wire formats from the command line.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.h"
#include "planet/proto/formats.h"
#include "planet/proto/numbers.h"
#include "planet/proto/tile.h"

namespace planet::tools {
namespace {

using generator::Path;
using generator::Status;
using Json = nlohmann::ordered_json;

// Tiles are small; a larger file is not one of ours (the whole planet at depth 12 is ~200 MB).
constexpr std::streamoff kMaxTileFileBytes = std::streamoff{1} << 30;

Json FactsJson(const proto::TileFacts& f) {
  const proto::PlanetInfo& p = f.planet;
  Json facts{{"format_version", f.format_version},
             {"generation_version", f.generation_version},
             {"seed", p.params.seed},
             {"roughness", p.params.roughness},
             {"variance", p.params.variance},
             {"water_fraction", p.water_fraction},
             {"sea_level", p.sea_level},
             {"planet_min_height", p.min_height},
             {"planet_max_height", p.max_height},
             {"path", f.path.ToString()},
             {"depth", f.depth},
             {"level", f.path.level() + f.depth},
             {"skirts", f.skirts},
             {"center", f.center},
             {"radius", f.radius},
             {"min_height", f.min_height},
             {"max_height", f.max_height},
             {"geometric_error", f.geometric_error},
             {"position_step", f.position_step}};
  if (p.params.detail_level > 0) {  // the fine-scale schedule, only where it is on
    facts["detail_level"] = p.params.detail_level;
    facts["detail_roughness"] = p.params.detail_roughness;
  }
  return facts;
}

void PrintJson(const Json& json) {
  std::cout << json.dump(2, ' ', false, Json::error_handler_t::replace) << '\n' << std::flush;
}

}  // namespace

int RunExport(const ExportOptions& options) {
  auto path = Path::FromString(options.path);
  if (!path.ok())
    return ReportError(Status(path.status().code(), "invalid path: " + path.status().message()));
  auto format = proto::ParseFormat(options.format);
  if (!format.ok()) return ReportError(format.status());
  auto info = proto::MakePlanetInfo(options.planet, options.water);
  if (!info.ok()) return ReportError(info.status());
  auto tile = proto::BuildTile(*info, *path, options.depth, options.skirts);
  if (!tile.ok()) return ReportError(tile.status());
  auto bytes = proto::Encode(*tile, *format);
  if (!bytes.ok()) return ReportError(bytes.status());
  // The facts as the file carries them (format_version is the encoder's, not the Tile's 0), so
  // that export and `planet decode` of its output print the same facts.
  auto written = proto::Decode(*bytes);
  if (!written.ok()) return ReportError(written.status());

  std::ofstream out(options.output, std::ios::binary | std::ios::trunc);
  out.write(bytes->data(), static_cast<std::streamsize>(bytes->size()));
  out.close();
  if (!out) {
    std::remove(options.output.c_str());
    return ReportError(
        Status::InvalidArgument("cannot write the output file " + OneLine(options.output, 100)));
  }
  Json summary{{"output", options.output},
               {"format", std::string(proto::FormatName(*format))},
               {"bytes", bytes->size()},
               {"vertices", tile->vertices.size()},
               {"triangles", tile->triangles.size()},
               {"bytes_per_triangle", static_cast<double>(bytes->size()) /
                                          static_cast<double>(tile->skirt_triangle_begin)}};
  summary["facts"] = FactsJson(written->facts);
  PrintJson(summary);
  return 0;
}

int RunDecode(const std::string& file) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) return ReportError(Status::InvalidArgument("cannot read " + OneLine(file, 100)));
  const std::streamoff size = in.tellg();
  if (size < 0 || size > kMaxTileFileBytes) {
    return ReportError(Status::OutOfRange("the file is larger than any tile (1 GiB)"));
  }
  std::string bytes(static_cast<size_t>(size), '\0');
  in.seekg(0);
  in.read(bytes.data(), size);
  if (!in) return ReportError(Status::InvalidArgument("cannot read " + OneLine(file, 100)));
  auto format = proto::DetectFormat(bytes);
  if (!format.ok()) return ReportError(format.status());
  auto tile = proto::Decode(bytes);
  if (!tile.ok()) return ReportError(tile.status());
  Json out{{"file", file},
           {"format", std::string(proto::FormatName(*format))},
           {"bytes", bytes.size()},
           {"vertices", tile->positions.size()},
           {"triangles", tile->triangles.size()},
           {"skirt_vertices", tile->positions.size() - tile->skirt_vertex_begin},
           {"skirt_triangles", tile->triangles.size() - tile->skirt_triangle_begin},
           {"has_normals", !tile->normals.empty()},
           {"has_colors", !tile->colors.empty()}};
  out["facts"] = FactsJson(tile->facts);
  PrintJson(out);
  return 0;
}

}  // namespace planet::tools
