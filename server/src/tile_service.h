// Tiles and planet metadata on demand: the cache, single flight and the generation pool.
//
// A request for a cached tile is answered at once. For a cold tile the first request starts one
// generation on the worker pool and every request for the same key that arrives meanwhile waits
// for that generation: N concurrent cold requests cost one generation and get the same bytes. A
// failed generation is reported to every waiter and not cached. When the pool's queue is full the
// request fails with an `unavailable` status (HTTP 503) instead of queueing without bound.
//
// A tile that has a gzip representation (fpt) gets it lazily: the first request that accepts gzip
// is answered with the identity bytes and schedules a gzip on the pool, whose result (or the
// finding that gzip does not pay) is cached beside the tile. So gzip is never on a request's path,
// and never paid for tiles no client asks compressed.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "histogram.h"
#include "planet/proto/tile.h"
#include "request.h"
#include "tile_cache.h"
#include "worker_pool.h"

namespace planet::server {

struct TileResult {
  Status status;       // ok, or why there is no tile
  CachedTilePtr tile;  // set when ok
  bool cache_hit = false;
};

class TileService {
 public:
  // seed, roughness, variance, detail level, detail roughness, water fraction.
  using PlanetIdKey = std::tuple<uint64_t, double, double, int, double, double>;

  struct Options {
    size_t cache_bytes = size_t{256} << 20;
    int workers = 2;
    size_t max_queued = 64;  // generations waiting for a worker
    // Renders the text kept with each representation as it enters the cache
    // (CachedTile::header_lines: the HTTP layer's reply headers, reply_headers.h), once, on the
    // worker; it counts in the entry's cost. Not called for a gzip that did not pay. Empty: none.
    std::function<std::string(const TileKey&, const CachedTile&)> render_headers;
    // The reply head to keep in send memory before each representation's body (called after
    // render_headers; empty: none). The HTTP layer gives there the head that most requests for
    // the representation get, so that such a reply goes out by reference from one
    // page-aligned range (CachedTile::reply; a large body alone, from where it lies in it): no
    // copy, and a client reading the reply at its own aligned offsets copies each page in aligned
    // pieces (docs/benchmarks.md, "The whole reply by reference"). Empty function: none.
    std::function<std::string(const TileKey&, const CachedTile&)> reply_head;
  };
  explicit TileService(const Options& options);

  // The cached tile, or nullptr (a counted miss). `accepts_gzip`: the client takes gzip, so the
  // gzip representation is returned where there is one (and scheduled where there is none yet).
  CachedTilePtr Lookup(const TileKey& key, bool accepts_gzip);
  // Lookup by a target that may be a tile's canonical one (TileCacheKey), without parsing it:
  // the cached tile (a counted hit) or nullptr, counting nothing, also when only the full Lookup
  // can answer (a gzip representation not made yet). `format`: the target's extension's.
  CachedTilePtr LookupCanonical(std::string_view target, proto::Format format, bool accepts_gzip);
  // Lookup, then on a miss a single-flight generation. Calls `done` exactly once, on this thread
  // (hit, refusal) or on a worker thread.
  void GetTile(const TileKey& key, bool accepts_gzip, std::function<void(TileResult)> done);
  // GetTile after Lookup has missed (and counted the miss).
  void GetTileAfterMiss(const TileKey& key, bool accepts_gzip,
                        std::function<void(TileResult)> done);
  // The planet's measured facts (sea level, height range); measured once on the pool (single
  // flight, shared with the tile generations that need them), then kept.
  void GetPlanet(const PlanetKey& key, std::function<void(StatusOr<proto::PlanetInfo>)> done);

  // Runs `task` on the generation pool (the query routes' computations); false, and `task`
  // dropped, if the pool's queue is full.
  bool Submit(std::function<void()> task) { return pool_.TrySubmit(std::move(task)); }

  TileCache::Stats cache_stats() const { return cache_.stats(); }
  uint64_t generations() const { return generations_.load(std::memory_order_relaxed); }
  // Planets measured (proto::MakePlanetInfo runs): one per distinct planet while it is kept.
  uint64_t measurements() const { return measurements_.load(std::memory_order_relaxed); }
  size_t queued() const { return pool_.queued(); }

  // The time of each successful generation (build + encode, on the worker), in seconds, with
  // upper bounds kGenerationBuckets.
  static constexpr std::array<double, 12> kGenerationBuckets = {
      0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 1.0};
  Histogram generation_times() const;

  // For tests: runs on the worker before each tile generation. An exception it throws is a
  // failed generation; blocking in it makes a generation slow. Empty: none.
  void SetGenerationHookForTesting(std::function<void(const TileKey&)> hook);

 private:
  using Waiter = std::function<void(TileResult)>;
  using PlanetWaiter = std::function<void(StatusOr<proto::PlanetInfo>)>;
  struct InFlight {
    std::vector<Waiter> waiters;
    bool gzip_wanted = false;  // a waiter accepts gzip: schedule the gzip representation
  };
  struct PlanetSlot {
    std::mutex measuring;                   // held by the one thread measuring the planet
    std::optional<proto::PlanetInfo> info;  // guarded by planets_mutex_
    std::vector<PlanetWaiter> waiters;      // GetPlanet calls waiting; guarded by planets_mutex_
  };

  std::shared_ptr<PlanetSlot> SlotFor(const PlanetKey& key);  // planets_mutex_ held
  StatusOr<proto::PlanetInfo> PlanetInfoFor(const PlanetKey& key);
  void Generate(const TileKey& key, const std::string& cache_key);
  void Complete(const std::string& cache_key, TileResult result);
  void RecordGenerationTime(int64_t micros);
  void ScheduleGzip(const TileKey& key, CachedTilePtr identity);
  // Puts `data` into `tile` (send memory, after any Options::reply_head) with its rendered
  // headers.
  void Store(const TileKey& key, CachedTile& tile, std::string_view data) const;

  TileCache cache_;
  const std::function<std::string(const TileKey&, const CachedTile&)> render_headers_;
  const std::function<std::string(const TileKey&, const CachedTile&)> reply_head_;
  std::mutex mutex_;  // guards in_flight_, gzip_in_flight_; held while a tile enters the cache
  std::unordered_map<std::string, InFlight> in_flight_;
  std::unordered_set<std::string> gzip_in_flight_;
  std::function<void(const TileKey&)> generation_hook_;  // guarded by mutex_
  std::mutex planets_mutex_;
  std::map<PlanetIdKey, std::shared_ptr<PlanetSlot>> planets_;
  std::atomic<uint64_t> generations_{0};
  std::atomic<uint64_t> measurements_{0};
  mutable std::mutex times_mutex_;
  Histogram generation_times_{kGenerationBuckets};  // guarded by times_mutex_
  WorkerPool pool_;  // last: joined first, while the members its tasks use still exist
};

}  // namespace planet::server
