// The renderer: a whole-planet mesh to an RGB image, lit and coloured by elevation (paper Fig. 9).
// No file formats here; see png_writer.h.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "planet/generator/subtree.h"
#include "planet/proto/palette.h"

namespace planet::tools {

using proto::Elevation;
using proto::ElevationColour;
using proto::IsWater;
using proto::Rgb;
using proto::ToByte;

enum class View {
  kGlobe,  // orthographic view of one hemisphere against black space
  kMap,    // equirectangular projection of the whole planet, 2:1
};

struct RenderSettings {
  View view = View::kGlobe;
  int size = 1024;  // image width in pixels; the globe is square, the map size x size / 2
  // Globe: the point that faces the viewer. Map: lon is the central meridian (lat unused).
  // The default looks at the Fig. 9 planet's (seed 0's) main continent from a little north.
  double lon_degrees = 0;
  double lat_degrees = 20;
  // Samples per pixel along each axis (anti-aliasing: level 11 triangles are smaller than a
  // pixel at 1024 px, so one sample per pixel sparkles).
  int samples = 2;
  // Height exaggeration for the shading normals only (1 = true geometry). Colours always use the
  // true heights.
  double relief = 1.0;
  Elevation elevation;
};

// The equirectangular map projection of `--view map` (for anything drawn like planet render's
// maps, e.g. examples/): the unit direction at image point (x, y), in pixels from the top left
// corner of a width x height map centred on longitude `lon_degrees`.
std::array<double, 3> MapDirection(double lon_degrees, double x, double y, int width, int height);

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // row-major, 3 bytes per pixel, top row first
};

// Called after each finished row with (rows done, rows in total).
using RowProgress = std::function<void(int, int)>;

// Precondition: `mesh` is a whole planet (GenerateSubtree(planet, Path(), level)) and the
// settings are valid (size >= 1, samples >= 1, relief > 0).
Image RenderPlanet(const generator::Subtree& mesh, const RenderSettings& settings,
                   const RowProgress& progress = {});

// The image dimensions the settings give.
int ImageWidth(const RenderSettings& settings);
int ImageHeight(const RenderSettings& settings);

}  // namespace planet::tools
