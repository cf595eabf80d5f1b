// planet: the command-line face of planet::generator. This file only wires CLI11 to the
// commands (commands.h); numeric options are taken as text and parsed strictly (numbers.h).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "commands.h"
#include "planet/proto/numbers.h"
#include "slopes.h"

namespace planet::tools {
namespace {

using generator::Status;
using generator::StatusOr;

// A default value as option text (the shortest form that reads back exactly).
std::string Text(double value) {
  std::string text;
  AppendJsonDouble(text, value);
  return text;
}

// The planet parameters as typed; converted after parsing. Defaults: the Fig. 9 planet.
struct PlanetText {
  std::string seed = std::to_string(generator::PlanetParams{}.seed);
  std::string roughness = Text(generator::PlanetParams{}.roughness);
  std::string variance = Text(generator::PlanetParams{}.variance);
  std::string detail_level = "0";
  std::string detail_roughness;  // empty: the default, kDefaultDetailRoughness
};

void AddPlanetOptions(CLI::App* command, PlanetText& text) {
  command->add_option("--seed", text.seed, "Planet seed, a decimal integer in [0, 2^64)")
      ->type_name("UINT")
      ->capture_default_str();
  command->add_option("--roughness", text.roughness, "R: per-level displacement factor, (0, 1]")
      ->type_name("R")
      ->capture_default_str();
  command->add_option("--variance", text.variance, "V: root displacement range, (0, 1]")
      ->type_name("V")
      ->capture_default_str();
  command
      ->add_option("--detail-level", text.detail_level,
                   "L_d: the level from which the fine-scale schedule applies, 0 (off)..30")
      ->type_name("L")
      ->capture_default_str();
  command
      ->add_option("--detail-roughness", text.detail_roughness,
                   "R_f: per-level displacement factor beyond --detail-level, (0, 1]; "
                   "default " +
                       Text(generator::kDefaultDetailRoughness) + ", needs --detail-level > 0")
      ->type_name("R_F");
}

// Converts the text of every option, stopping at the first error.
class Converter {
 public:
  Converter& Uint64(const std::string& text, const char* name, uint64_t& out) {
    return Take(ParseUint64(text, name), out);
  }
  Converter& Int(const std::string& text, const char* name, int& out) {
    return Take(ParseInt(text, name), out);
  }
  Converter& Double(const std::string& text, const char* name, double& out) {
    return Take(ParseDouble(text, name), out);
  }
  Converter& Planet(const PlanetText& text, generator::PlanetParams& out) {
    Uint64(text.seed, "seed", out.seed)
        .Double(text.roughness, "roughness", out.roughness)
        .Double(text.variance, "variance", out.variance)
        .Int(text.detail_level, "detail-level", out.detail_level);
    if (!text.detail_roughness.empty()) {
      Double(text.detail_roughness, "detail-roughness", out.detail_roughness);
      if (status_.ok() && out.detail_level == 0) {
        status_ = Status::InvalidArgument("--detail-roughness needs --detail-level > 0");
      }
    }
    return *this;
  }
  const Status& status() const { return status_; }

 private:
  template <typename T>
  Converter& Take(StatusOr<T> value, T& out) {
    if (!status_.ok()) return *this;
    if (value.ok()) {
      out = *value;
    } else {
      status_ = value.status();
    }
    return *this;
  }
  Status status_;
};

// CLI11's errors as one line on stderr, cut short if they quote a long argument.
std::string FailureMessage(const CLI::App*, const CLI::Error& e) {
  return "planet: error: " + OneLine(e.what(), 200) + " (try --help)\n";
}

int Main(int argc, char** argv) {
  CLI::App app{
      "Fractal Planet (Willemse & Hawick 2013): generate, inspect and render planets made by "
      "midpoint displacement on a subdivided tetrahedron. Output is JSON on stdout.",
      "planet"};
  app.failure_message(FailureMessage);
  app.set_version_flag("--version", "planet " PLANET_VERSION);
  app.require_subcommand(1);

  // stats
  StatsOptions stats;
  PlanetText stats_planet;
  std::string stats_water = Text(stats.water), stats_level = std::to_string(stats.level);
  CLI::App* stats_cmd = app.add_subcommand(
      "stats", "Generate the whole planet at --level and report heights, sea level, uniformity");
  AddPlanetOptions(stats_cmd, stats_planet);
  stats_cmd->add_option("--water", stats_water, "Water fraction of the surface, by area, [0, 1]")
      ->type_name("W")
      ->capture_default_str();
  stats_cmd
      ->add_option("--level", stats_level,
                   "Levels of subdivision (the paper's N; leaves at path level N + 1), 0..11")
      ->type_name("N")
      ->capture_default_str();

  // neighbors
  std::string neighbors_path;
  CLI::App* neighbors_cmd = app.add_subcommand(
      "neighbors", "The three-adjacency neighbours of a node (paper Table 3): bottom, left, right");
  neighbors_cmd->add_option("path", neighbors_path, "Node path: letters L, T, C, R, e.g. CCLLL")
      ->required();

  // subtree
  SubtreeOptions subtree;
  PlanetText subtree_planet;
  std::string subtree_depth;
  CLI::App* subtree_cmd = app.add_subcommand(
      "subtree", "The mesh of a node's subtree: vertices [x, y, z, height] and triangles");
  subtree_cmd->add_option("path", subtree.path, "Node path (L, T, C, R letters; \"\" = the planet)")
      ->required();
  subtree_cmd->add_option("--depth", subtree_depth, "Levels below the node, 0..12 (>= 1 for \"\")")
      ->type_name("D")
      ->required();
  AddPlanetOptions(subtree_cmd, subtree_planet);

  // bounds
  BoundsOptions bounds;
  PlanetText bounds_planet;
  CLI::App* bounds_cmd = app.add_subcommand(
      "bounds", "Analytic bounds of nodes' subtrees (radii, sphere, geometric error), unfetched");
  bounds_cmd->add_option("paths", bounds.paths, "Node paths (L, T, C, R letters; \"\" = the root)")
      ->required();
  AddPlanetOptions(bounds_cmd, bounds_planet);

  // render
  RenderOptions render;
  PlanetText render_planet;
  const RenderSettings& d = render.settings;
  std::string render_water = Text(render.water), render_level = std::to_string(render.level);
  std::string render_size = std::to_string(d.size), render_samples = std::to_string(d.samples);
  std::string render_lon = Text(d.lon_degrees), render_lat = Text(d.lat_degrees);
  std::string render_relief = Text(d.relief), render_view = "globe";
  CLI::App* render_cmd = app.add_subcommand(
      "render", "Render the planet to a PNG, coloured by elevation (the paper's Fig. 9)");
  AddPlanetOptions(render_cmd, render_planet);
  render_cmd->add_option("--water", render_water, "Water fraction of the surface, [0, 1]")
      ->type_name("W")
      ->capture_default_str();
  render_cmd
      ->add_option("--level", render_level,
                   "Levels of subdivision (the paper's N; leaves at path level N + 1), 0..11")
      ->type_name("N")
      ->capture_default_str();
  render_cmd->add_option("--size", render_size, "Image width in pixels (the map is 2:1)")
      ->type_name("PX")
      ->capture_default_str();
  render_cmd->add_option("-o,--output", render.output, "Output PNG file")->capture_default_str();
  render_cmd->add_option("--view", render_view, "globe (one hemisphere) or map (equirectangular)")
      ->check(CLI::IsMember({"globe", "map"}))
      ->capture_default_str();
  render_cmd->add_option("--lon", render_lon, "Longitude facing the viewer / map centre, degrees")
      ->type_name("DEG")
      ->capture_default_str();
  render_cmd->add_option("--lat", render_lat, "Latitude facing the viewer (globe), degrees")
      ->type_name("DEG")
      ->capture_default_str();
  render_cmd->add_option("--samples", render_samples, "Anti-aliasing samples per axis, 1..8")
      ->type_name("N")
      ->capture_default_str();
  render_cmd
      ->add_option("--relief", render_relief,
                   "Height exaggeration for shading only (colours use true heights)")
      ->type_name("F")
      ->capture_default_str();
  render_cmd->add_flag("-q,--quiet", render.quiet, "No progress lines on stderr");

  // export
  ExportOptions exporting;
  PlanetText export_planet;
  std::string export_water = Text(exporting.water), export_depth;
  CLI::App* export_cmd = app.add_subcommand(
      "export", "Write one tile (a node's subtree) as glb, drc or fpt (proto/SPEC.md)");
  AddPlanetOptions(export_cmd, export_planet);
  export_cmd->add_option("--water", export_water, "Water fraction (sea level for colours), [0, 1]")
      ->type_name("W")
      ->capture_default_str();
  export_cmd->add_option("--path", exporting.path, "Node path (L, T, C, R); \"\" = the planet")
      ->required();
  export_cmd->add_option("--depth", export_depth, "Levels below the node, 0..12 (>= 1 for \"\")")
      ->type_name("D")
      ->required();
  export_cmd->add_option("--format", exporting.format, "glb, drc or fpt")
      ->check(CLI::IsMember({"glb", "drc", "fpt"}))
      ->required();
  export_cmd->add_flag("--skirts", exporting.skirts,
                       "Add skirts: border vertices lowered by the geometric error");
  export_cmd->add_option("-o,--output", exporting.output, "Output file")->required();

  // tileset
  TilesetCommandOptions tileset;
  PlanetText tileset_planet;
  std::string tileset_water = Text(tileset.water), tileset_levels = std::to_string(tileset.levels),
              tileset_depth = std::to_string(tileset.depth), tileset_radius = Text(tileset.radius);
  CLI::App* tileset_cmd = app.add_subcommand(
      "tileset",
      "Write a static 3D Tiles 1.1 tileset of a node's subtree into a folder: tileset.json, "
      "tilesets/*.json and tiles/*.glb (docs/api.md section 21)");
  AddPlanetOptions(tileset_cmd, tileset_planet);
  tileset_cmd
      ->add_option("--water", tileset_water, "Water fraction (sea level for colours), [0, 1]")
      ->type_name("W")
      ->capture_default_str();
  tileset_cmd
      ->add_option("--path", tileset.path, "Top node (L, T, C, R); \"\" or root = the planet")
      ->required();
  tileset_cmd->add_option("--levels", tileset_levels, "Node levels below the top node, 0..6")
      ->type_name("N")
      ->capture_default_str();
  tileset_cmd->add_option("--depth", tileset_depth, "Each tile: its node's subtree of depth 1..8")
      ->type_name("D")
      ->capture_default_str();
  tileset_cmd->add_option("--radius", tileset_radius, "Planet radius in metres (root transform)")
      ->type_name("M")
      ->capture_default_str();
  tileset_cmd->add_option("-o,--output", tileset.output, "Output folder (created)")->required();

  // decode
  std::string decode_file;
  CLI::App* decode_cmd =
      app.add_subcommand("decode", "Decode a tile file (any format): its facts and counts");
  decode_cmd->add_option("file", decode_file, "A .glb, .drc or .fpt file")->required();

  // slopes
  SlopeOptions slopes;
  PlanetText slopes_planet;
  std::string slopes_levels = "8-30", slopes_samples = std::to_string(slopes.samples);
  CLI::App* slopes_cmd = app.add_subcommand(
      "slopes", "Slope statistics of leaf triangles by leaf level, sampled area-uniformly");
  AddPlanetOptions(slopes_cmd, slopes_planet);
  slopes_cmd->add_option("--levels", slopes_levels, "Leaf (path) levels, A-B or A, 1..30")
      ->type_name("A-B")
      ->capture_default_str();
  slopes_cmd
      ->add_option("--samples", slopes_samples,
                   "Sample points per level (each the <= 256 leaves of a node under it), 1..100000")
      ->type_name("N")
      ->capture_default_str();

  // height, raycast, lattice: the HTTP API's queries, locally. --level is the leaf's path level.
  HeightOptions height;
  PlanetText height_planet;
  std::string height_level;
  CLI::App* height_cmd = app.add_subcommand(
      "height", "Where the ray from the centre along --dir meets the mesh of leaf level --level");
  AddPlanetOptions(height_cmd, height_planet);
  height_cmd->add_option("--dir", height.dir, "Direction x,y,z (any length, not zero)")
      ->type_name("X,Y,Z")
      ->required();
  height_cmd
      ->add_option("--level", height_level,
                   "Leaf level: the path level of the mesh's triangles, 1..30 (as in the HTTP API)")
      ->type_name("L")
      ->required();

  RaycastOptions raycast;
  PlanetText raycast_planet;
  std::string raycast_level, raycast_max = "inf";
  CLI::App* raycast_cmd = app.add_subcommand(
      "raycast", "The first point where a ray meets the mesh of leaf level --level, or null");
  AddPlanetOptions(raycast_cmd, raycast_planet);
  raycast_cmd->add_option("--origin", raycast.origin, "Ray origin x,y,z in planet radii")
      ->type_name("X,Y,Z")
      ->required();
  raycast_cmd->add_option("--dir", raycast.dir, "Ray direction x,y,z (any length, not zero)")
      ->type_name("X,Y,Z")
      ->required();
  raycast_cmd->add_option("--level", raycast_level, "Leaf level (path level), 1..30")
      ->type_name("L")
      ->required();
  raycast_cmd->add_option("--max-distance", raycast_max, "Longest hit distance, planet radii")
      ->type_name("D")
      ->capture_default_str();

  LatticeOptions lattice;
  PlanetText lattice_planet;
  std::string lattice_level;
  CLI::App* lattice_cmd = app.add_subcommand(
      "lattice",
      "The vertices of leaf level --level with their neighbours (proto/spec/lattice.md)");
  AddPlanetOptions(lattice_cmd, lattice_planet);
  lattice_cmd->add_option("--level", lattice_level, "Leaf level (path level), 1..10")
      ->type_name("L")
      ->required();
  lattice_cmd->add_option("--format", lattice.format, "json or bin")
      ->check(CLI::IsMember({"json", "bin"}))
      ->required();
  lattice_cmd->add_option("-o,--output", lattice.output, "Output file")->required();

  // After the subcommands, which would otherwise inherit it.
  app.footer(
      "Examples:\n"
      "  planet render -o planet.png          the paper's Fig. 9 planet, 1024 px globe\n"
      "  planet render --view map -o map.png  the same planet as an equirectangular map\n"
      "  planet stats --level 8 --seed 3\n"
      "  planet neighbors CCLLL\n"
      "  planet subtree CC --depth 4 --seed 7\n"
      "  planet bounds CC CCLLL\n"
      "  planet export --path CCLLL --depth 6 --format glb -o tile.glb\n"
      "  planet decode tile.glb\n"
      "  planet slopes --detail-level 9 --levels 8-30\n"
      "  planet height --dir 0.3,-0.5,0.8 --level 20\n"
      "  planet raycast --origin 0,0,3 --dir 0,0.01,-1 --level 16\n"
      "  planet lattice --level 6 --format bin -o cells.bin\n"
      "  planet tileset --path CC --levels 2 -o cc-tileset\n"
      "Run 'planet COMMAND --help' for a command's options.");

  // CLI11 would report an unknown command as "a subcommand is required"; name it instead.
  const auto is_command = [&](const char* arg) {
    for (const CLI::App* c :
         {stats_cmd, neighbors_cmd, subtree_cmd, bounds_cmd, render_cmd, export_cmd, decode_cmd,
          slopes_cmd, height_cmd, raycast_cmd, lattice_cmd, tileset_cmd}) {
      if (c->check_name(arg)) return true;
    }
    return false;
  };
  if (argc >= 2 && argv[1][0] != '-' && !is_command(argv[1])) {
    std::fprintf(
        stderr,
        "planet: error: unknown command '%s'; the commands are stats, neighbors, subtree, "
        "bounds, render, export, decode, slopes, height, raycast, lattice and tileset (try "
        "--help)\n",
        OneLine(argv[1], 40).c_str());
    return kExitUsage;
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitUsage;
  }

  Converter convert;
  if (stats_cmd->parsed()) {
    convert.Planet(stats_planet, stats.planet)
        .Double(stats_water, "water", stats.water)
        .Int(stats_level, "level", stats.level);
    return convert.status().ok() ? RunStats(stats) : ReportError(convert.status());
  }
  if (neighbors_cmd->parsed()) return RunNeighbors(neighbors_path);
  if (subtree_cmd->parsed()) {
    convert.Planet(subtree_planet, subtree.planet).Int(subtree_depth, "depth", subtree.depth);
    return convert.status().ok() ? RunSubtree(subtree) : ReportError(convert.status());
  }
  if (bounds_cmd->parsed()) {
    convert.Planet(bounds_planet, bounds.planet);
    return convert.status().ok() ? RunBounds(bounds) : ReportError(convert.status());
  }
  if (export_cmd->parsed()) {
    convert.Planet(export_planet, exporting.planet)
        .Double(export_water, "water", exporting.water)
        .Int(export_depth, "depth", exporting.depth);
    return convert.status().ok() ? RunExport(exporting) : ReportError(convert.status());
  }
  if (decode_cmd->parsed()) return RunDecode(decode_file);
  if (slopes_cmd->parsed()) {
    convert.Planet(slopes_planet, slopes.planet).Int(slopes_samples, "samples", slopes.samples);
    if (convert.status().ok()) {
      if (Status s = ParseLevelRange(slopes_levels, slopes.first_level, slopes.last_level);
          !s.ok()) {
        return ReportError(s);
      }
    }
    return convert.status().ok() ? RunSlopes(slopes) : ReportError(convert.status());
  }
  if (height_cmd->parsed()) {
    convert.Planet(height_planet, height.planet).Int(height_level, "level", height.level);
    return convert.status().ok() ? RunHeight(height) : ReportError(convert.status());
  }
  if (raycast_cmd->parsed()) {
    convert.Planet(raycast_planet, raycast.planet)
        .Int(raycast_level, "level", raycast.level)
        .Double(raycast_max, "max-distance", raycast.max_distance);
    return convert.status().ok() ? RunRaycast(raycast) : ReportError(convert.status());
  }
  if (lattice_cmd->parsed()) {
    convert.Planet(lattice_planet, lattice.planet).Int(lattice_level, "level", lattice.level);
    return convert.status().ok() ? RunLattice(lattice) : ReportError(convert.status());
  }
  if (tileset_cmd->parsed()) {
    convert.Planet(tileset_planet, tileset.planet)
        .Double(tileset_water, "water", tileset.water)
        .Int(tileset_levels, "levels", tileset.levels)
        .Int(tileset_depth, "depth", tileset.depth)
        .Double(tileset_radius, "radius", tileset.radius);
    return convert.status().ok() ? RunTileset(tileset) : ReportError(convert.status());
  }
  // render
  RenderSettings& s = render.settings;
  s.view = render_view == "map" ? View::kMap : View::kGlobe;
  convert.Planet(render_planet, render.planet)
      .Double(render_water, "water", render.water)
      .Int(render_level, "level", render.level)
      .Int(render_size, "size", s.size)
      .Double(render_lon, "lon", s.lon_degrees)
      .Double(render_lat, "lat", s.lat_degrees)
      .Int(render_samples, "samples", s.samples)
      .Double(render_relief, "relief", s.relief);
  return convert.status().ok() ? RunRender(render) : ReportError(convert.status());
}

}  // namespace
}  // namespace planet::tools

int main(int argc, char** argv) { return planet::tools::Main(argc, argv); }
