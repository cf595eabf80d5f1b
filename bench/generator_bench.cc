// Generator benchmarks (Google Benchmark). Figures and the commands that reproduce them are in
// docs/benchmarks.md; run on one core: `taskset -c 0 build/bin/planet-bench`.
#include <benchmark/benchmark.h>

#include "planet/generator/bounds.h"
#include "planet/generator/path.h"
#include "planet/generator/pointer_tree.h"
#include "planet/generator/subtree.h"

namespace planet::generator {
namespace {

const Planet& Fig9Planet() {
  static const Planet planet = *Planet::Create(PlanetParams{});
  return planet;
}

// A node at level 10, as the BM_Subtree/8 asks: its depth-8 subtree has 65,536 leaves.
Path Level10Path() { return *Path::FromString("CTRLCTRLCT"); }

void BM_Subtree(benchmark::State& state) {
  const int depth = static_cast<int>(state.range(0));
  const Path path = Level10Path();
  for (auto _ : state) {
    auto subtree = GenerateSubtree(Fig9Planet(), path, depth);
    benchmark::DoNotOptimize(subtree->vertices.data());
  }
  const double vertices = static_cast<double>(SubtreeVertexCount(path, depth));
  state.counters["vertices_per_second"] =
      benchmark::Counter(vertices, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["triangles"] = static_cast<double>(SubtreeTriangleCount(depth));
}
BENCHMARK(BM_Subtree)->DenseRange(4, 10, 2)->Unit(benchmark::kMicrosecond);

void BM_NodeCorners(benchmark::State& state) {
  const Path path = *Path::FromString(std::string(static_cast<size_t>(state.range(0)), 'C'));
  for (auto _ : state) benchmark::DoNotOptimize(ComputeNodeCorners(Fig9Planet(), path));
}
BENCHMARK(BM_NodeCorners)->Arg(10)->Arg(30);

void BM_NodeBounds(benchmark::State& state) {
  const Path path = Level10Path();
  for (auto _ : state) benchmark::DoNotOptimize(ComputeNodeBounds(Fig9Planet(), path));
}
BENCHMARK(BM_NodeBounds);

void BM_Neighbour(benchmark::State& state) {
  Path path = *Path::FromString("CCLLLTRCRTLLCRTTCLRCLTTRCLRTCL");
  for (auto _ : state) {
    path = path.left().bottom().right();
    benchmark::DoNotOptimize(path);
  }
}
BENCHMARK(BM_Neighbour);

// The argument is the paper's number of subdivisions N: 4^(N+1) triangles.
void BM_WholePlanetDirect(benchmark::State& state) {
  const int subdivisions = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto mesh = GenerateSubtree(Fig9Planet(), Path(), subdivisions + 1);
    benchmark::DoNotOptimize(mesh->vertices.data());
  }
  state.counters["triangles"] = static_cast<double>(SubtreeTriangleCount(subdivisions + 1));
}
BENCHMARK(BM_WholePlanetDirect)->Arg(8)->Unit(benchmark::kMillisecond);

void BM_WholePlanetPaperPointerTree(benchmark::State& state) {
  const int subdivisions = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto tree = PointerTree::Build(Fig9Planet(), subdivisions);
    benchmark::DoNotOptimize(tree->vertex_count());
  }
  state.counters["triangles"] = static_cast<double>(SubtreeTriangleCount(subdivisions + 1));
}
BENCHMARK(BM_WholePlanetPaperPointerTree)->Arg(8)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace planet::generator

BENCHMARK_MAIN();
