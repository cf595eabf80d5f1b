// Wire format benchmarks (docs/benchmarks.md): bytes per triangle and encode/decode time of each
// format for a depth-8 tile (65,536 triangles) of the default planet, next to gzipped
// quantized-mesh-1.0. Run: `taskset -c 0 build/bin/planet-proto-bench`.
#include <benchmark/benchmark.h>

#include "planet/proto/formats.h"
#include "planet/proto/tile.h"
#include "quantized_mesh.h"

namespace planet::proto {
namespace {

const PlanetInfo& DefaultPlanet() {
  static const PlanetInfo info = *MakePlanetInfo({}, kDefaultWaterFraction);
  return info;
}

const Path kTilePath = *Path::FromString("CTRLCTRLCT");  // level 10, as BM_Subtree/8

const Tile& DepthEightTile() {
  static const Tile tile = *BuildTile(DefaultPlanet(), kTilePath, 8, false);
  return tile;
}

void SetBytesCounters(benchmark::State& state, size_t bytes) {
  state.counters["bytes"] = static_cast<double>(bytes);
  state.counters["bytes_per_triangle"] =
      static_cast<double>(bytes) / static_cast<double>(DepthEightTile().skirt_triangle_begin);
}

void BM_BuildTile(benchmark::State& state) {
  for (auto _ : state) {
    auto tile = BuildTile(DefaultPlanet(), kTilePath, 8, false);
    benchmark::DoNotOptimize(tile->vertices.data());
  }
}
BENCHMARK(BM_BuildTile)->Unit(benchmark::kMillisecond);

void BM_Encode(benchmark::State& state) {
  const Format format = static_cast<Format>(state.range(0));
  size_t bytes = 0;
  for (auto _ : state) {
    auto encoded = Encode(DepthEightTile(), format);
    bytes = encoded->size();
    benchmark::DoNotOptimize(encoded->data());
  }
  SetBytesCounters(state, bytes);
  state.SetLabel(std::string(FormatName(format)));
}
BENCHMARK(BM_Encode)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

void BM_Decode(benchmark::State& state) {
  const Format format = static_cast<Format>(state.range(0));
  const std::string encoded = *Encode(DepthEightTile(), format);
  for (auto _ : state) {
    auto decoded = Decode(encoded);
    benchmark::DoNotOptimize(decoded->positions.data());
  }
  SetBytesCounters(state, encoded.size());
  state.SetLabel(std::string(FormatName(format)));
}
BENCHMARK(BM_Decode)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

void BM_EncodeQuantizedMeshGzip(benchmark::State& state) {
  size_t bytes = 0;
  for (auto _ : state) {
    const std::string gz = bench::Gzip(bench::EncodeQuantizedMesh(DepthEightTile()));
    bytes = gz.size();
    benchmark::DoNotOptimize(gz.data());
  }
  SetBytesCounters(state, bytes);
  state.SetLabel("quantized-mesh-1.0 + gzip");
}
BENCHMARK(BM_EncodeQuantizedMeshGzip)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace planet::proto

BENCHMARK_MAIN();
