// `planet tileset`: a static 3D Tiles 1.1 tileset of a node's subtree on disk (tileset.json,
// tilesets/*.json, tiles/*.glb), the same JSON as the server's tileset routes (proto/tileset.h)
// with links to files instead of URLs, so any static web server can serve the folder.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.h"
#include "planet/proto/formats.h"
#include "planet/proto/tile.h"
#include "planet/proto/tileset.h"

namespace planet::tools {
namespace {

using generator::Child;
using generator::Path;
using generator::Status;
namespace fs = std::filesystem;

const proto::TilesetLinks kFileLinks{"tiles/{path}.glb", "tiles/root.glb", "tilesets/{path}.json"};

Status WriteFile(const fs::path& file, std::string_view bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) return Status::InvalidArgument("cannot write " + OneLine(file.string(), 100));
  return Status::Ok();
}

// Every node from `top` down to `last_level`, parents before children.
std::vector<Path> Nodes(Path top, int last_level) {
  std::vector<Path> nodes = {top};
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i].level() >= last_level) continue;
    for (Child c : {Child::kLeft, Child::kTop, Child::kCentre, Child::kRight}) {
      nodes.push_back(nodes[i].child(c));
    }
  }
  return nodes;
}

}  // namespace

int RunTileset(const TilesetCommandOptions& options) {
  const std::string path_text = options.path == "root" ? "" : options.path;
  auto top = Path::FromString(path_text);
  if (!top.ok()) {
    return ReportError(Status(top.status().code(), "invalid path: " + top.status().message()));
  }
  if (options.levels < 0 || options.levels > kMaxTilesetLevels) {
    return ReportError(
        Status::OutOfRange("levels must be between 0 and " + std::to_string(kMaxTilesetLevels)));
  }
  if (options.depth < 1 || options.depth > kMaxTilesetTileDepth) {
    return ReportError(
        Status::OutOfRange("depth must be between 1 and " + std::to_string(kMaxTilesetTileDepth)));
  }
  proto::TilesetOptions tileset;
  tileset.tile_depth = options.depth;
  tileset.max_node_level = top->level() + options.levels;
  tileset.radius_metres = options.radius;
  if (tileset.max_node_level + tileset.tile_depth > Path::kMaxLevel) {
    return ReportError(Status::OutOfRange("level(path) + levels + depth must be at most 30"));
  }
  auto planet = generator::Planet::Create(options.planet);
  if (!planet.ok()) return ReportError(planet.status());
  auto info = proto::MakePlanetInfo(options.planet, options.water);
  if (!info.ok()) return ReportError(info.status());
  // Validates the radius before anything is written.
  auto entry = proto::BuildTilesetJson(*planet, *top, true, tileset, kFileLinks);
  if (!entry.ok()) return ReportError(entry.status());

  const fs::path dir = options.output;
  std::error_code error;
  fs::create_directories(dir / "tiles", error);
  if (!error) fs::create_directories(dir / "tilesets", error);
  if (error) {
    return ReportError(
        Status::InvalidArgument("cannot create the folders of " + OneLine(dir.string(), 100)));
  }
  uint64_t bytes = entry->size(), tiles = 0, files = 1;
  if (Status s = WriteFile(dir / "tileset.json", *entry); !s.ok()) return ReportError(s);
  for (const Path node : Nodes(*top, tileset.max_node_level)) {
    const std::string name = node.is_root() ? "root" : node.ToString();
    if (node != *top && proto::StartsTilesetFile(*top, node, tileset)) {
      auto json = proto::BuildTilesetJson(*planet, node, false, tileset, kFileLinks);
      if (!json.ok()) return ReportError(json.status());
      if (Status s = WriteFile(dir / "tilesets" / (name + ".json"), *json); !s.ok()) {
        return ReportError(s);
      }
      bytes += json->size();
      ++files;
    }
    auto tile = proto::BuildTile(*info, node, options.depth, !node.is_root());
    if (!tile.ok()) return ReportError(tile.status());
    auto glb = proto::Encode(*tile, proto::Format::kGlb);
    if (!glb.ok()) return ReportError(glb.status());
    if (Status s = WriteFile(dir / "tiles" / (name + ".glb"), *glb); !s.ok()) return ReportError(s);
    bytes += glb->size();
    ++tiles;
  }
  const nlohmann::ordered_json summary{
      {"output", dir.string()},
      {"tileset", (dir / "tileset.json").string()},
      {"path", top->is_root() ? std::string("root") : top->ToString()},
      {"tile_depth", options.depth},
      {"deepest_node_level", tileset.max_node_level},
      {"tiles", tiles},
      {"tileset_files", files},
      {"bytes", bytes}};
  std::cout << summary.dump(2) << '\n' << std::flush;
  return 0;
}

}  // namespace planet::tools
