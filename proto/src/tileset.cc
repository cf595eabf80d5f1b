// The 3D Tiles 1.1 tileset files of the planet's quad-tree (tileset.h): one JSON file per node
// whose level starts a file, its tiles written depth first with analytic bounds.
#include "planet/proto/tileset.h"

#include <algorithm>
#include <array>

#include "planet/generator/bounds.h"
#include "planet/proto/formats.h"
#include "planet/proto/numbers.h"
#include "planet/proto/quantization.h"
#include "planet/proto/tile.h"

namespace planet::proto {
namespace {

using generator::Child;
using generator::Path;
using generator::Planet;
using generator::Status;
using generator::StatusOr;

constexpr Child kChildren[] = {Child::kLeft, Child::kTop, Child::kCentre, Child::kRight};

bool SafeForJsonString(const std::string& text) {
  return std::none_of(text.begin(), text.end(), [](char c) {
    return c == '"' || c == '\\' || static_cast<unsigned char>(c) < 0x20;
  });
}

struct Writer {
  const Planet& planet;
  const TilesetOptions& options;
  const TilesetLinks& links;
  std::string prefix;        // "" in the entry file, "../" in tilesets/
  int file_last_level = 0;   // nodes deeper than this are links to their own file
  std::string root_members;  // written first in the file's root tile (the entry's transform)
  std::string out;

  void Number(double value) { AppendJsonDouble(out, value); }

  // The node's bounding sphere in the z-up tile frame, and its content's geometric error.
  void BoundsAndError(Path node) {
    const generator::NodeBounds bounds = generator::ComputeNodeBounds(planet, node);
    const int leaf_level = node.level() + options.tile_depth;
    const double error = LeafGeometricError(planet, leaf_level);
    // Skirt vertices lie up to `error` below a border vertex; quantised positions move by at
    // most sqrt(3)/2 steps.
    const double pad = (node.is_root() ? 0 : error) + 2 * PositionStep(leaf_level);
    const std::array<double, 3>& c = bounds.center;
    out += R"("boundingVolume":{"sphere":[)";
    Number(c[0]);
    out += ',';
    Number(c[2] == 0 ? 0.0 : -c[2]);  // glTF y-up -> 3D Tiles z-up: (x, y, z) -> (x, -z, y)
    out += ',';
    Number(c[1]);
    out += ',';
    Number(bounds.radius + pad);
    out += R"(]},"geometricError":)";
    Number(error);
  }

  void Tile(Path node, bool is_file_root) {
    out += '{';
    if (is_file_root) out += root_members;
    BoundsAndError(node);
    if (is_file_root) out += R"(,"refine":"REPLACE")";
    const bool own_file = !is_file_root && node.level() > file_last_level;
    out += R"(,"content":{"uri":")";
    out += prefix;
    if (own_file) {
      out += FillPathTemplate(links.tileset, node);
    } else {
      out += node.is_root() ? links.root_tile : FillPathTemplate(links.tile, node);
    }
    out += "\"}";
    if (!own_file && node.level() < options.max_node_level) {
      out += R"(,"children":[)";
      for (Child child : kChildren) {
        if (child != Child::kLeft) out += ',';
        Tile(node.child(child), false);
      }
      out += ']';
    }
    out += '}';
  }
};

}  // namespace

std::string TilesetVersion() {
  return "tileset" + std::to_string(kTilesetFormatVersion) + "-generation" +
         std::to_string(kGenerationVersion) + "-glb" + std::to_string(kGlbFormatVersion);
}

std::string FillPathTemplate(const std::string& uri_template, Path path) {
  std::string out = uri_template;
  const std::string letters = path.is_root() ? "root" : path.ToString();
  for (size_t at = out.find("{path}"); at != std::string::npos;
       at = out.find("{path}", at + letters.size())) {
    out.replace(at, 6, letters);
  }
  return out;
}

bool StartsTilesetFile(Path entry_top, Path node, const TilesetOptions& options) {
  const int below = node.level() - entry_top.level();
  return below >= 0 && below % options.levels_per_file == 0 &&
         node.level() <= options.max_node_level;
}

StatusOr<std::string> BuildTilesetJson(const Planet& planet, Path top, bool entry,
                                       const TilesetOptions& options, const TilesetLinks& links) {
  if (options.tile_depth < 0 || options.tile_depth > Path::kMaxLevel ||
      options.levels_per_file < 1 || options.max_node_level < 0 ||
      options.max_node_level + options.tile_depth > Path::kMaxLevel) {
    return Status::InvalidArgument("tileset options out of range");
  }
  if (!(options.radius_metres > 0 && options.radius_metres < 1e300)) {
    return Status::InvalidArgument("the tileset radius must be positive and finite");
  }
  if (!SafeForJsonString(links.tile) || !SafeForJsonString(links.root_tile) ||
      !SafeForJsonString(links.tileset)) {
    return Status::InvalidArgument("tileset links must not need escaping in JSON");
  }
  if (top.level() > options.max_node_level) {
    return Status::OutOfRange("the node is deeper than the tileset's deepest level");
  }
  Writer writer{
      planet, options, links, entry ? "" : "../", top.level() + options.levels_per_file - 1,
      {},     {}};
  std::string& out = writer.out;
  out.reserve(size_t{400} << 10);
  out += R"({"asset":{"version":"1.1","tilesetVersion":")";
  out += TilesetVersion();
  out += R"(","generator":"fractal-planet, generation )";
  AppendJsonUint(out, kGenerationVersion);
  out += R"("},"geometricError":)";
  // The error of drawing nothing: at least that of the node's flat triangle (the root's: its
  // whole extent), and never below its own tile's.
  const double top_error = std::max(generator::ComputeNodeBounds(planet, top).geometric_error,
                                    LeafGeometricError(planet, top.level() + options.tile_depth));
  writer.Number(top_error);
  out += R"(,"root":)";
  if (entry) {
    // Column-major: the unit planet scaled to the radius, centred on the frame's origin.
    writer.root_members = R"("transform":[)";
    for (int i = 0; i < 16; ++i) {
      if (i > 0) writer.root_members += ',';
      AppendJsonDouble(writer.root_members,
                       i == 15 ? 1.0 : (i % 5 == 0 ? options.radius_metres : 0.0));
    }
    writer.root_members += "],";
  }
  writer.Tile(top, true);
  out += '}';
  return out;
}

}  // namespace planet::proto
