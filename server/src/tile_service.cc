#include "planet/server/tile_service.h"

#include <new>
#include <optional>
#include <utility>

#include "http_util.h"
#include "planet/proto/formats.h"

namespace planet::server {
namespace {

// Planets whose measured facts are kept; past this the table starts afresh (they are cheap).
constexpr size_t kMaxPlanets = 1024;

TileService::PlanetIdKey PlanetId(const PlanetKey& key) {
  return {key.params.seed, key.params.roughness, key.params.variance, key.water_fraction};
}

}  // namespace

TileService::TileService(const Options& options)
    : cache_(options.cache_bytes), pool_(options.workers, options.max_queued) {}

void TileService::GetTile(const TileKey& key, std::function<void(TileResult)> done) {
  const std::string cache_key = TileCacheKey(key);
  if (CachedTilePtr hit = cache_.Lookup(cache_key)) {
    done({Status::Ok(), std::move(hit), true});
    return;
  }
  {
    std::lock_guard lock(mutex_);
    if (auto it = in_flight_.find(cache_key); it != in_flight_.end()) {
      it->second.push_back(std::move(done));
      return;
    }
    // A generation may have finished since the lookup above: it fills the cache under this lock.
    // (Not counted again: this request has had its miss.)
    if (CachedTilePtr hit = cache_.Lookup(cache_key, /*count=*/false)) {
      done({Status::Ok(), std::move(hit), true});
      return;
    }
    in_flight_[cache_key].push_back(std::move(done));
  }
  const bool queued = pool_.TrySubmit([this, key, cache_key] { Generate(key, cache_key); });
  if (!queued) {
    Complete(cache_key,
             {Status::Unavailable("the server is busy generating tiles; retry shortly"), nullptr});
  }
}

void TileService::SetGenerationHookForTesting(std::function<void(const TileKey&)> hook) {
  std::lock_guard lock(mutex_);
  generation_hook_ = std::move(hook);
}

void TileService::Generate(const TileKey& key, const std::string& cache_key) {
  TileResult result;
  try {
    std::function<void(const TileKey&)> hook;
    {
      std::lock_guard lock(mutex_);
      hook = generation_hook_;
    }
    if (hook) hook(key);
    auto info = PlanetInfoFor(key.planet);
    if (!info.ok()) {
      Complete(cache_key, {info.status(), nullptr});
      return;
    }
    auto tile = proto::BuildTile(*info, key.path, key.depth, key.skirts);
    if (!tile.ok()) {
      Complete(cache_key, {tile.status(), nullptr});
      return;
    }
    auto bytes = proto::Encode(*tile, key.format);
    if (!bytes.ok()) {
      Complete(cache_key, {bytes.status(), nullptr});
      return;
    }
    generations_.fetch_add(1, std::memory_order_relaxed);
    auto cached = std::make_shared<CachedTile>();
    cached->facts = tile->facts;
    cached->bytes = std::move(*bytes);
    if (key.format == proto::Format::kFpt) {
      // glb and drc are Draco-compressed already; gzip can still shave fpt's headers and runs.
      std::string gz = Gzip(cached->bytes);
      if (!gz.empty() && gz.size() < cached->bytes.size()) cached->gzip = std::move(gz);
    }
    result = {Status::Ok(), std::move(cached)};
  } catch (const std::bad_alloc&) {
    result = {Status::Unavailable("not enough memory to generate the tile"), nullptr};
  } catch (...) {
    result = {Status::Internal("tile generation failed"), nullptr};
  }
  Complete(cache_key, std::move(result));
}

void TileService::Complete(const std::string& cache_key, TileResult result) {
  std::vector<Waiter> waiters;
  {
    std::lock_guard lock(mutex_);
    if (result.status.ok()) cache_.Insert(cache_key, result.tile);
    auto it = in_flight_.find(cache_key);
    if (it != in_flight_.end()) {
      waiters = std::move(it->second);
      in_flight_.erase(it);
    }
  }
  for (Waiter& waiter : waiters) {
    try {
      waiter(result);
    } catch (...) {
      // A waiter that fails must not keep the others from their answer (Api's waiters answer
      // their own failures).
    }
  }
}

std::optional<proto::PlanetInfo> TileService::CachedPlanetInfo(const PlanetKey& key) {
  std::lock_guard lock(planets_mutex_);
  const auto it = planets_.find(PlanetId(key));
  if (it == planets_.end()) return std::nullopt;
  return it->second;
}

StatusOr<proto::PlanetInfo> TileService::PlanetInfoFor(const PlanetKey& key) {
  if (std::optional<proto::PlanetInfo> known = CachedPlanetInfo(key)) return *known;
  auto info = proto::MakePlanetInfo(key.params, key.water_fraction);
  if (!info.ok()) return info;
  std::lock_guard lock(planets_mutex_);
  if (planets_.size() >= kMaxPlanets) planets_.clear();
  planets_.emplace(PlanetId(key), *info);
  return info;
}

void TileService::GetPlanet(const PlanetKey& key,
                            std::function<void(StatusOr<proto::PlanetInfo>)> done) {
  if (std::optional<proto::PlanetInfo> known = CachedPlanetInfo(key)) {
    done(*known);
    return;
  }
  auto shared_done = std::make_shared<decltype(done)>(std::move(done));
  const bool queued = pool_.TrySubmit([this, key, shared_done] {
    // `done` exactly once: a measurement that throws is an internal error, and `done` itself is
    // not called again if it throws.
    StatusOr<proto::PlanetInfo> info = Status::Internal("planet measurement failed");
    try {
      info = PlanetInfoFor(key);
    } catch (...) {
    }
    (*shared_done)(std::move(info));
  });
  if (!queued) (*shared_done)(Status::Unavailable("the server is busy; retry shortly"));
}

}  // namespace planet::server
