// Time and peak memory of building the whole planet, by the direct generator or by the paper's
// pointer tree, each in a fresh process so that peak RSS is the method's own. N is the paper's
// "levels of subdivision" (Fig. 9: 11, i.e. 4^12 = 16.8 M triangles):
//   build/bin/planet-whole-planet-bench direct 11
//   build/bin/planet-whole-planet-bench paper 11
// Prints one JSON line.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "planet/generator/pointer_tree.h"
#include "planet/generator/subtree.h"

using namespace planet::generator;

int main(int argc, char** argv) {
  if (argc != 3 || (std::strcmp(argv[1], "direct") != 0 && std::strcmp(argv[1], "paper") != 0)) {
    std::fprintf(stderr, "usage: %s direct|paper SUBDIVISIONS\n", argv[0]);
    return 2;
  }
  const bool paper = std::strcmp(argv[1], "paper") == 0;
  const int subdivisions = std::atoi(argv[2]);
  const Planet planet = *Planet::Create(PlanetParams{});
  const auto start = std::chrono::steady_clock::now();
  size_t vertices = 0, triangles = 0;
  if (paper) {
    auto tree = PointerTree::Build(planet, subdivisions);
    if (!tree.ok()) {
      std::fprintf(stderr, "%s\n", tree.status().ToString().c_str());
      return 1;
    }
    vertices = tree->vertex_count();
    triangles = SubtreeTriangleCount(subdivisions + 1);
  } else {
    auto mesh = GenerateSubtree(planet, Path(), subdivisions + 1);
    if (!mesh.ok()) {
      std::fprintf(stderr, "%s\n", mesh.status().ToString().c_str());
      return 1;
    }
    vertices = mesh->vertices.size();
    triangles = mesh->triangles.size();
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf(
      "{\"method\": \"%s\", \"subdivisions\": %d, \"vertices\": %zu, \"triangles\": %zu, "
      "\"seconds\": %.3f, \"peak_rss_mib\": %.1f}\n",
      paper ? "paper" : "direct", subdivisions, vertices, triangles, seconds,
      static_cast<double>(usage.ru_maxrss) / 1024.0);
  return 0;
}
