// Tiles and planet metadata on demand: the cache, single flight and the generation pool.
//
// A request for a cached tile is answered at once. For a cold tile the first request starts one
// generation on the worker pool and every request for the same key that arrives meanwhile waits
// for that generation: N concurrent cold requests cost one generation and get the same bytes. A
// failed generation is reported to every waiter and not cached. When the pool's queue is full the
// request fails with an `unavailable` status (HTTP 503) instead of queueing without bound.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "planet/proto/tile.h"
#include "planet/server/request.h"
#include "planet/server/tile_cache.h"
#include "planet/server/worker_pool.h"

namespace planet::server {

struct TileResult {
  Status status;       // ok, or why there is no tile
  CachedTilePtr tile;  // set when ok
  bool cache_hit = false;
};

class TileService {
 public:
  using PlanetIdKey = std::tuple<uint64_t, double, double, double>;

  struct Options {
    size_t cache_bytes = size_t{256} << 20;
    int workers = 2;
    size_t max_queued = 64;  // generations waiting for a worker
  };
  explicit TileService(const Options& options);

  // Calls `done` exactly once, on this thread (hit, refusal) or on a worker thread.
  void GetTile(const TileKey& key, std::function<void(TileResult)> done);
  // The planet's measured facts (sea level, height range); computed on the pool, then cached.
  void GetPlanet(const PlanetKey& key, std::function<void(StatusOr<proto::PlanetInfo>)> done);

  TileCache::Stats cache_stats() const { return cache_.stats(); }
  uint64_t generations() const { return generations_.load(std::memory_order_relaxed); }
  size_t queued() const { return pool_.queued(); }

  // For tests: runs on the worker before each tile generation. An exception it throws is a
  // failed generation; blocking in it makes a generation slow. Empty: none.
  void SetGenerationHookForTesting(std::function<void(const TileKey&)> hook);

 private:
  using Waiter = std::function<void(TileResult)>;
  std::optional<proto::PlanetInfo> CachedPlanetInfo(const PlanetKey& key);
  StatusOr<proto::PlanetInfo> PlanetInfoFor(const PlanetKey& key);
  void Generate(const TileKey& key, const std::string& cache_key);
  void Complete(const std::string& cache_key, TileResult result);

  TileCache cache_;
  std::mutex mutex_;  // guards in_flight_; held while a finished tile enters the cache
  std::unordered_map<std::string, std::vector<Waiter>> in_flight_;
  std::function<void(const TileKey&)> generation_hook_;  // guarded by mutex_
  std::mutex planets_mutex_;
  std::map<PlanetIdKey, proto::PlanetInfo> planets_;
  std::atomic<uint64_t> generations_{0};
  WorkerPool pool_;  // last: joined first, while the members its tasks use still exist
};

}  // namespace planet::server
