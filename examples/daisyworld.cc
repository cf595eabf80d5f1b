// Daisyworld (Watson & Lovelock 1983) on the planet's cells, the kind of model the Fractal Planet
// paper was made for: the lattice of one leaf level (generator/lattice.h) is the grid, its
// heights decide land and sea (sea level by area, generator/stats.h), neighbours carry heat.
//
// Each land cell holds white and black daisies (fractions w, b) on bare ground; the sea holds
// none. Every step a cell's temperature relaxes towards the radiative balance of its albedo
// under an insolation that falls with latitude, and diffuses towards its neighbours' mean; each
// daisy grows at β(T) = 1 - 0.003265 (22.5 - T)² of its own local temperature (black daisies
// run warmer, white ones cooler) on the bare ground left and dies at rate γ. Dark daisies spread
// where it is cold, white ones where it is hot, and together they regulate the planet's
// temperature. The end state is written as a PNG map in planet render's projection and a JSON
// summary on stdout.
//
//   daisyworld --level 7 --steps 300 --size 1024 -o daisyworld.png [--seed 0] [--luminosity 1]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "planet/generator/lattice.h"
#include "planet/generator/stats.h"
#include "planet/generator/subtree.h"
#include "planet/generator/surface.h"
#include "png_writer.h"
#include "render.h"

namespace {

using planet::generator::Lattice;
using planet::generator::Planet;

// Watson & Lovelock's constants.
constexpr double kSolarFlux = 917;  // W m^-2
constexpr double kStefanBoltzmann = 5.67e-8;
constexpr double kAlbedoWhite = 0.75, kAlbedoBlack = 0.25, kAlbedoGround = 0.5, kAlbedoSea = 0.1;
constexpr double kDeathRate = 0.3;
constexpr double kLocalHeating = 20;    // K per unit albedo difference (their q')
constexpr double kSeedFraction = 0.01;  // daisies never die out completely

struct Settings {
  uint64_t seed = 0;
  int level = 7;
  int steps = 300;
  double luminosity = 1.0;
  double water = 0.71113;
  double diffusion = 0.2;   // share of the neighbours' mean temperature taken per step
  double relaxation = 0.5;  // share of the radiative temperature taken per step
  int size = 1024;
  std::string output = "daisyworld.png";
};

struct Cells {
  std::vector<bool> land;
  std::vector<double> insolation;  // relative to the equator's
  std::vector<double> white, black, temperature;
};

double Growth(double celsius) {
  const double d = 22.5 - celsius;
  return std::max(0.0, 1 - 0.003265 * d * d);
}

double Albedo(const Cells& c, size_t i) {
  if (!c.land[i]) return kAlbedoSea;
  return c.white[i] * kAlbedoWhite + c.black[i] * kAlbedoBlack +
         (1 - c.white[i] - c.black[i]) * kAlbedoGround;
}

void Step(const Lattice& lattice, const Settings& s, Cells& c) {
  const size_t n = c.land.size();
  std::vector<double> next(n);
  for (size_t i = 0; i < n; ++i) {
    const double flux = kSolarFlux * s.luminosity * c.insolation[i];
    const double radiative = std::pow(flux * (1 - Albedo(c, i)) / kStefanBoltzmann, 0.25) - 273.15;
    double mean = 0;
    const int degree = lattice.degree(i);
    for (int k = 0; k < degree; ++k) mean += c.temperature[lattice.neighbours[i][k]];
    mean /= degree;
    const double t = c.temperature[i];
    next[i] = t + s.relaxation * (radiative - t) + s.diffusion * (mean - t);
  }
  c.temperature = std::move(next);
  for (size_t i = 0; i < n; ++i) {
    if (!c.land[i]) continue;
    const double a = Albedo(c, i), t = c.temperature[i];
    const double bare = std::max(0.0, 1 - c.white[i] - c.black[i]);
    const double white_t = t + kLocalHeating * (a - kAlbedoWhite);
    const double black_t = t + kLocalHeating * (a - kAlbedoBlack);
    const double w = c.white[i] + c.white[i] * (bare * Growth(white_t) - kDeathRate);
    const double b = c.black[i] + c.black[i] * (bare * Growth(black_t) - kDeathRate);
    c.white[i] = std::max(kSeedFraction, w);
    c.black[i] = std::max(kSeedFraction, b);
    const double total = c.white[i] + c.black[i];
    if (total > 1) c.white[i] /= total, c.black[i] /= total;
  }
}

// The cell a map pixel shows: the corner nearest the point where the pixel's direction meets the
// lattice's own mesh (SurfaceAt at the lattice's level; leaf i of the whole-planet mesh is the
// leaf whose path digits are i).
size_t CellAt(const Planet& planet, const planet::generator::Subtree& mesh,
              const std::array<double, 3>& d) {
  const auto surface = planet::generator::SurfaceAt(planet, d, mesh.depth);
  const uint64_t leaf = surface->leaf.id() >> (64 - 2 * mesh.depth);
  const auto& corners = mesh.triangles[leaf];
  size_t best = corners[0];
  double best_dot = -2;
  for (uint32_t v : corners) {
    const auto& p = mesh.vertices[v];
    const double dot = (p.x * d[0] + p.y * d[1] + p.z * d[2]) / std::hypot(p.x, p.y, p.z);
    if (dot > best_dot) best_dot = dot, best = v;
  }
  return best;
}

int Run(const Settings& s) {
  auto planet = Planet::Create({s.seed, 0.65, 0.1});
  if (!planet.ok())
    return std::fprintf(stderr, "daisyworld: %s\n", planet.status().ToString().c_str()), 1;
  auto lattice = planet::generator::BuildLattice(*planet, s.level);
  if (!lattice.ok())
    return std::fprintf(stderr, "daisyworld: %s\n", lattice.status().ToString().c_str()), 1;
  auto mesh = planet::generator::GenerateSubtree(*planet, planet::generator::Path(), s.level);
  auto png = planet::tools::PngFile::Open(s.output);
  if (!png.ok())
    return std::fprintf(stderr, "daisyworld: %s\n", png.status().ToString().c_str()), 1;
  const double sea_level = planet::generator::SeaLevel(*mesh, s.water);

  const size_t n = lattice->vertices.size();
  Cells c;
  c.land.resize(n);
  c.insolation.resize(n);
  c.white.assign(n, kSeedFraction);
  c.black.assign(n, kSeedFraction);
  c.temperature.assign(n, 0.0);
  size_t land_cells = 0;
  for (size_t i = 0; i < n; ++i) {
    const auto& v = lattice->vertices[i];
    c.land[i] = v.height > sea_level;
    land_cells += c.land[i];
    // The planet's z axis (tetrahedron vertex a) is its rotation axis, as in planet render.
    const double sin_lat = v.z / std::hypot(v.x, v.y, v.z);
    c.insolation[i] = 0.35 + 0.75 * std::sqrt(std::max(0.0, 1 - sin_lat * sin_lat));
  }
  for (int step = 0; step < s.steps; ++step) Step(*lattice, s, c);

  double white = 0, black = 0, temperature = 0;
  for (size_t i = 0; i < n; ++i) {
    temperature += c.temperature[i];
    if (c.land[i]) white += c.white[i], black += c.black[i];
  }
  planet::tools::Image image;
  image.width = s.size;
  image.height = std::max(1, s.size / 2);
  image.rgb.resize(size_t{3} * image.width * image.height);
  for (int row = 0; row < image.height; ++row) {
    for (int col = 0; col < image.width; ++col) {
      const auto d =
          planet::tools::MapDirection(0, col + 0.5, row + 0.5, image.width, image.height);
      const size_t i = CellAt(*planet, *mesh, d);
      double r = 0.10, g = 0.25, b = 0.55;  // sea
      if (c.land[i]) {
        const double w = c.white[i], k = c.black[i], bare = std::max(0.0, 1 - w - k);
        r = w * 0.95 + k * 0.12 + bare * 0.55;
        g = w * 0.95 + k * 0.12 + bare * 0.42;
        b = w * 0.90 + k * 0.15 + bare * 0.25;
      }
      uint8_t* out = &image.rgb[3 * (static_cast<size_t>(row) * image.width + col)];
      out[0] = planet::tools::ToByte(r), out[1] = planet::tools::ToByte(g),
      out[2] = planet::tools::ToByte(b);
    }
  }
  if (auto written = png->Write(image); !written.ok()) {
    return std::fprintf(stderr, "daisyworld: %s\n", written.ToString().c_str()), 1;
  }
  const double land = static_cast<double>(std::max<size_t>(land_cells, 1));
  std::printf(
      "{\"level\":%d,\"cells\":%zu,\"land_cells\":%zu,\"steps\":%d,\"mean_temperature_c\":%.3f,"
      "\"white_cover\":%.4f,\"black_cover\":%.4f,\"map\":\"%s\"}\n",
      s.level, n, land_cells, s.steps, temperature / static_cast<double>(n), white / land,
      black / land, s.output.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Daisyworld on the planet's lattice: land from the heights, a PNG map at the end",
               "daisyworld"};
  Settings s;
  app.add_option("--seed", s.seed, "Planet seed")->capture_default_str();
  app.add_option("--level", s.level, "Lattice leaf level (cells: 4^L / 2 + 2), 1..10")
      ->check(CLI::Range(1, planet::generator::kMaxLatticeLevel))
      ->capture_default_str();
  app.add_option("--steps", s.steps, "Time steps")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  app.add_option("--luminosity", s.luminosity, "Solar luminosity, relative")
      ->check(CLI::Range(0.1, 3.0))
      ->capture_default_str();
  app.add_option("--water", s.water, "Water fraction by area")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--size", s.size, "Map width in pixels (2:1)")
      ->check(CLI::Range(2, 8192))
      ->capture_default_str();
  app.add_option("-o,--output", s.output, "Output PNG")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  return Run(s);
}
