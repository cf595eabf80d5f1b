// Ray-casting renderer: every sample is a direction from the planet's centre, located in the
// quad-tree (locator.h), coloured by the interpolated height and lit from the leaf triangle's
// normal. The view ignores parallax: directions are taken on the unit sphere, so the silhouette
// is a clean disc (relief is a few percent of the radius for V = 0.1 and shows in the shading
// instead).
#include "render.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include "locator.h"
#include "vec3.h"

namespace planet::tools {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
// The globe's radius as a fraction of half the image: a thin margin of space around it.
constexpr double kGlobeScale = 0.94;
constexpr double kAmbient = 0.22;

class Shader {
 public:
  Shader(const generator::Subtree& mesh, const RenderSettings& settings)
      : mesh_(mesh), locator_(mesh), settings_(settings) {}

  // The shaded colour where `direction` (unit) meets the surface, lit from `light` (unit). The
  // diffuse term is divided by `flat_brightness`, the value level ground gets, so that the map's
  // hill shading draws level ground at full brightness.
  Rgb Shade(Vec3 direction, Vec3 light, double flat_brightness) const {
    const LeafHit hit = locator_.Locate(direction);
    const auto& corners = mesh_.triangles[hit.triangle];
    const generator::Vertex* v[3] = {&mesh_.vertices[corners[0]], &mesh_.vertices[corners[1]],
                                     &mesh_.vertices[corners[2]]};
    double height = 0;
    for (int i = 0; i < 3; ++i) height += hit.weight[i] * v[i]->height;
    const Elevation& e = settings_.elevation;
    const Rgb colour = ElevationColour(height, e);

    Vec3 normal = direction;  // the sea is a level surface
    if (!IsWater(height, e)) {
      // The leaf's own facet, with heights scaled by `relief`: p' = p (1 + relief h) / (1 + h).
      Vec3 q[3];
      for (int i = 0; i < 3; ++i) {
        const double scale = (1.0 + settings_.relief * v[i]->height) / (1.0 + v[i]->height);
        q[i] = scale * Position(*v[i]);
      }
      normal = Normalize(Cross(q[1] - q[0], q[2] - q[0]));
    }
    const double diffuse = std::max(0.0, Dot(normal, light));
    const double brightness =
        std::min(1.0, kAmbient + (1.0 - kAmbient) * diffuse / flat_brightness);
    return {colour.r * brightness, colour.g * brightness, colour.b * brightness};
  }

 private:
  const generator::Subtree& mesh_;
  PlanetLocator locator_;
  const RenderSettings& settings_;
};

// Accumulates the samples of one pixel.
struct PixelSum {
  Rgb sum;
  void Add(Rgb c) { sum = {sum.r + c.r, sum.g + c.g, sum.b + c.b}; }
  void Store(uint8_t* out, int count) const {
    const double inv = 1.0 / count;
    out[0] = ToByte(sum.r * inv);
    out[1] = ToByte(sum.g * inv);
    out[2] = ToByte(sum.b * inv);
  }
};

void RenderGlobe(const Shader& shader, const RenderSettings& s, Image& image,
                 const RowProgress& progress) {
  const double lon = s.lon_degrees * kDegree, lat = s.lat_degrees * kDegree;
  const Vec3 toward_viewer = FromLonLat(lon, lat);
  const Vec3 right = EastAt(lon);
  const Vec3 up = NorthAt(lon, lat);
  // Sunlight from the upper left, somewhat in front: a lit face with a terminator on the right.
  const Vec3 light = Normalize(-0.55 * right + 0.45 * up + 0.70 * toward_viewer);
  const int n = s.samples;
  const double half = 0.5 * image.width;
  const double radius = kGlobeScale * half;
  for (int row = 0; row < image.height; ++row) {
    for (int col = 0; col < image.width; ++col) {
      PixelSum pixel;
      for (int sy = 0; sy < n; ++sy) {
        for (int sx = 0; sx < n; ++sx) {
          const double u = (col + (sx + 0.5) / n - half) / radius;
          const double v = (half - (row + (sy + 0.5) / n)) / radius;
          const double rr = u * u + v * v;
          if (rr >= 1.0) continue;  // space: black
          const Vec3 d = u * right + v * up + std::sqrt(1.0 - rr) * toward_viewer;
          pixel.Add(shader.Shade(d, light, 1.0));
        }
      }
      pixel.Store(&image.rgb[3 * (static_cast<size_t>(row) * image.width + col)], n * n);
    }
    if (progress) progress(row + 1, image.height);
  }
}

void RenderMap(const Shader& shader, const RenderSettings& s, Image& image,
               const RowProgress& progress) {
  const double centre = s.lon_degrees * kDegree;
  const int n = s.samples;
  // Hill shading: light from the north-west, 45° above the horizon, as on relief maps; flat
  // ground is drawn at full brightness.
  const double elevation = 45 * kDegree;
  const double flat = std::sin(elevation);
  for (int row = 0; row < image.height; ++row) {
    for (int col = 0; col < image.width; ++col) {
      PixelSum pixel;
      for (int sy = 0; sy < n; ++sy) {
        const double y = row + (sy + 0.5) / n;
        const double lat = std::numbers::pi * (0.5 - y / image.height);
        for (int sx = 0; sx < n; ++sx) {
          const double x = col + (sx + 0.5) / n;
          const double lon = centre + 2 * std::numbers::pi * (x / image.width - 0.5);
          const std::array<double, 3> m =
              MapDirection(s.lon_degrees, x, y, image.width, image.height);
          const Vec3 d = {m[0], m[1], m[2]};
          const Vec3 light =
              std::cos(elevation) * std::numbers::sqrt2 / 2 * (NorthAt(lon, lat) - EastAt(lon)) +
              std::sin(elevation) * d;
          pixel.Add(shader.Shade(d, light, flat));
        }
      }
      pixel.Store(&image.rgb[3 * (static_cast<size_t>(row) * image.width + col)], n * n);
    }
    if (progress) progress(row + 1, image.height);
  }
}

}  // namespace

std::array<double, 3> MapDirection(double lon_degrees, double x, double y, int width, int height) {
  const double lat = std::numbers::pi * (0.5 - y / height);
  const double lon = lon_degrees * kDegree + 2 * std::numbers::pi * (x / width - 0.5);
  const Vec3 d = FromLonLat(lon, lat);
  return {d.x, d.y, d.z};
}

int ImageWidth(const RenderSettings& settings) { return settings.size; }

int ImageHeight(const RenderSettings& settings) {
  return settings.view == View::kMap ? std::max(1, settings.size / 2) : settings.size;
}

Image RenderPlanet(const generator::Subtree& mesh, const RenderSettings& settings,
                   const RowProgress& progress) {
  assert(settings.size >= 1 && settings.samples >= 1 && settings.relief > 0);
  Image image;
  image.width = ImageWidth(settings);
  image.height = ImageHeight(settings);
  image.rgb.assign(size_t{3} * image.width * image.height, 0);
  const Shader shader(mesh, settings);
  if (settings.view == View::kGlobe) {
    RenderGlobe(shader, settings, image, progress);
  } else {
    RenderMap(shader, settings, image, progress);
  }
  return image;
}

}  // namespace planet::tools
