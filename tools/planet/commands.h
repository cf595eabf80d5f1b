// The tool's commands. Each validates its options, writes JSON to stdout and returns the process
// exit code; errors go to stderr as one line, "planet: error: ...", with exit code 1.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "planet/generator/planet.h"
#include "planet/generator/status.h"
#include "planet/proto/numbers.h"
#include "planet/proto/tileset.h"
#include "render.h"

namespace planet::tools {

using proto::AppendJsonDouble;
using proto::AppendJsonUint;
using proto::OneLine;
using proto::ParseDouble;
using proto::ParseInt;
using proto::ParseUint64;

inline constexpr int kExitError = 1;  // bad input or a failed write
inline constexpr int kExitUsage = 2;  // the command line did not parse

// `--level` counts the paper's "levels of subdivision" N (docs/generation.md, "Levels"): the
// passes of Algorithm 2 after the four faces, so the leaves are at path level N + 1 and a level N
// planet is GenerateSubtree(planet, Path(), N + 1). The paper's Fig. 9 planet (Willemse & Hawick
// 2013) is N = 11 (16.8 M triangles) with 71.113% water.
inline constexpr int kDefaultLevel = 11;
inline constexpr int kMaxLevel = 11;  // leaves at kMaxSubtreeDepth
constexpr int LeafLevel(int level) { return level + 1; }
inline constexpr double kDefaultWater = 0.71113;

struct StatsOptions {
  generator::PlanetParams planet;
  double water = kDefaultWater;
  int level = kDefaultLevel;  // levels of subdivision, 0..kMaxLevel
};

struct SubtreeOptions {
  generator::PlanetParams planet;
  std::string path;
  int depth = 0;
};

struct BoundsOptions {
  generator::PlanetParams planet;
  std::vector<std::string> paths;
};

struct RenderOptions {
  generator::PlanetParams planet;
  double water = kDefaultWater;
  int level = kDefaultLevel;  // levels of subdivision, 0..kMaxLevel
  std::string output = "planet.png";
  bool quiet = false;
  // size, view, lon, lat, samples, relief; elevation is filled in by the command.
  RenderSettings settings;
};

struct ExportOptions {
  generator::PlanetParams planet;
  double water = kDefaultWater;
  std::string path;  // "" exports the whole planet
  int depth = 0;
  std::string format;  // glb, drc or fpt
  bool skirts = false;
  std::string output;
};

// The queries (query_commands.cc). `level` is the leaf's path level, 1..30, as in the HTTP API
// (docs/api.md, "Queries"), not the levels of subdivision of stats and render.
struct HeightOptions {
  generator::PlanetParams planet;
  std::string dir;  // "x,y,z"
  int level = 0;
};
struct RaycastOptions {
  generator::PlanetParams planet;
  std::string origin, dir;  // "x,y,z"
  int level = 0;
  double max_distance = 0;  // +infinity: unbounded
};
struct LatticeOptions {
  generator::PlanetParams planet;
  int level = 0;       // the lattice's leaf level, 1..generator::kMaxLatticeLevel
  std::string format;  // json or bin (proto/spec/lattice.md)
  std::string output;
};
// Prints the answer of GET .../height: {"height","point","normal","path"}.
int RunHeight(const HeightOptions& options);
// Prints the answer of GET .../raycast: {"hit":{...}} or {"hit":null}.
int RunRaycast(const RaycastOptions& options);
// Writes the lattice file and prints its facts.
int RunLattice(const LatticeOptions& options);
// `planet tileset`: at most this many node levels below --path (4^6 = 4,096 tiles at the last).
inline constexpr int kMaxTilesetLevels = 6;
inline constexpr int kMaxTilesetTileDepth = 8;  // as the server's tiles

struct TilesetCommandOptions {
  generator::PlanetParams planet;
  double water = kDefaultWater;
  std::string path;  // "" or "root": the whole planet
  int levels = 3;    // node levels below path
  int depth = 6;     // each node's glb: its subtree at this depth
  double radius = proto::kEarthMeanRadiusMetres;
  std::string output;
};

int RunStats(const StatsOptions& options);
// Writes one tile in a wire format (proto/SPEC.md) and prints its facts as JSON.
int RunExport(const ExportOptions& options);
// Decodes a tile file of any format and prints its facts and counts as JSON.
int RunDecode(const std::string& file);
int RunNeighbors(const std::string& path_text);
int RunSubtree(const SubtreeOptions& options);
// The analytic bounds of nodes (ComputeNodeBounds) and the geometric error of a tile whose leaves
// are at each node's level (LeafGeometricError), as JSON.
int RunBounds(const BoundsOptions& options);
int RunRender(const RenderOptions& options);
// Writes a static 3D Tiles tileset (proto/tileset.h) into a folder and prints a summary.
int RunTileset(const TilesetCommandOptions& options);

// The planet parameters as JSON fields: seed, roughness, variance, and detail_level and
// detail_roughness when the fine-scale schedule is on (so output without it is unchanged).
void AddPlanetJson(nlohmann::ordered_json& json, const generator::PlanetParams& params);

// Prints "planet: error: <message>" (one line, shortened) to stderr; returns kExitError.
int ReportError(const generator::Status& status);

}  // namespace planet::tools
