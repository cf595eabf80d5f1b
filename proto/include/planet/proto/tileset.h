// The planet as an OGC 3D Tiles 1.1 tileset (docs/api.md §21): the quad-tree's nodes as tiles whose
// content is the node's glb tile, refined by REPLACE, split into JSON files of a few levels each
// (external tilesets) so that none grows past a few hundred KB. A pure function of the planet's
// parameters and the links it is given: the server's tileset routes and `planet tileset` share it.
//
// Frames and units
// ----------------
// A glb tile's positions are in the planet frame, planet radius 1, y the generator's y axis. 3D
// Tiles reads glTF content as y-up and turns it z-up, (x, y, z) -> (x, -z, y), before any tile
// transform; so every bounding sphere here is in that z-up tile frame, the planet's y axis
// becoming the tileset's z axis (Earth-centred frames' north). The entry file's root transform
// scales the unit planet to `radius_metres`. As 3D Tiles 1.1 says (and CesiumJS and cesium-native
// do), a transform's scale scales geometric errors too: every geometricError here is in planet
// radii, which the root transform turns into metres, so a client's screen-space error is
//
//     sse = geometricError * radius_metres * viewport_px / (2 tan(fov / 2) * distance_metres),
//
// the formula of proto/lod.h. A tile's error is the tile's own `geometric_error` fact
// (LeafGeometricError at its leaf level); its bounding sphere the node's analytic bounds
// (generator/bounds.h) widened by the skirts' drop and the position quantisation, computed
// without generating anything.
//
// Files
// -----
// The entry file (tileset.json) lies beside the folders `tiles/` and `tilesets/`; every other file
// lies in `tilesets/`. A file for node P holds P and the nodes below it down to
// levels_per_file - 1 levels further, with glb content; the nodes levels_per_file below P are
// tiles whose content is their own file (until max_node_level). Links are given relative to the
// entry file's folder; in the files of `tilesets/` they get a "../" in front.
#pragma once

#include <cstdint>
#include <string>

#include "planet/generator/path.h"
#include "planet/generator/planet.h"
#include "planet/generator/status.h"

namespace planet::proto {

// Earth's mean radius (IUGG), the default size of the planet in a tileset.
inline constexpr double kEarthMeanRadiusMetres = 6371000;
// The version of the tileset JSON this library writes: bump it when the JSON for the same
// planet and options changes.
inline constexpr uint32_t kTilesetFormatVersion = 1;

// asset.tilesetVersion of every tileset file, "tileset1-generation1-glb1": the tileset format,
// generation and glb format versions, which change whenever the bytes behind an unchanged URL
// would (the URLs name the planet). CesiumJS appends it to every URI it derives from a file, as
// `?v=` or `&v=`, after the URI's own parameters; the server takes it there (docs/api.md §21).
std::string TilesetVersion();

// Node levels per tileset file: 85 tiles with content and 256 links to further files, ~65 KB.
inline constexpr int kTilesetLevelsPerFile = 4;

struct TilesetOptions {
  int tile_depth = 6;                             // each node's content: its subtree at this depth
  int levels_per_file = kTilesetLevelsPerFile;    // 1 or more
  int max_node_level = 24;                        // the deepest node; <= 30 - tile_depth
  double radius_metres = kEarthMeanRadiusMetres;  // the entry file's root transform
};

// URI templates relative to the entry file's folder; "{path}" is replaced by the node's path
// (letters). They must not contain '"', '\\' or control characters.
struct TilesetLinks {
  std::string tile;       // content of a node, e.g. "tiles/{path}.glb?depth=6&skirts=1"
  std::string root_tile;  // content of the whole planet (no border, so no skirts), no "{path}"
  std::string tileset;    // a node's own file, e.g. "tilesets/{path}.json"
};

// The JSON of the tileset file of node `top`: the entry file (with asset, the root transform and
// URIs as given) when `entry`, else the external file in tilesets/. Errors: invalid_argument for
// bad options or links, out_of_range when `top` is deeper than options.max_node_level.
generator::StatusOr<std::string> BuildTilesetJson(const generator::Planet& planet,
                                                  generator::Path top, bool entry,
                                                  const TilesetOptions& options,
                                                  const TilesetLinks& links);

// Whether a node below the entry node `entry_top` starts a file of its own (its level is a
// multiple of levels_per_file below entry_top's, and it is no deeper than max_node_level).
// Precondition: entry_top contains node.
bool StartsTilesetFile(generator::Path entry_top, generator::Path node,
                       const TilesetOptions& options);

// "{path}" of a template replaced: the path's letters ("root" for the whole planet).
std::string FillPathTemplate(const std::string& uri_template, generator::Path path);

}  // namespace planet::proto
