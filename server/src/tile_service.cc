#include "tile_service.h"

#include <chrono>
#include <new>
#include <optional>
#include <utility>

#include "gzip.h"
#include "planet/proto/formats.h"

namespace planet::server {
namespace {

// Planets whose measured facts are kept; past this the table starts afresh (they are cheap).
constexpr size_t kMaxPlanets = 1024;

TileService::PlanetIdKey PlanetId(const PlanetKey& key) {
  return {key.params.seed,         key.params.roughness,        key.params.variance,
          key.params.detail_level, key.params.detail_roughness, key.water_fraction};
}

constexpr std::string_view kGzipKeySuffix = "+gzip";
std::string GzipCacheKey(const std::string& identity_key) {
  return identity_key + std::string(kGzipKeySuffix);
}

}  // namespace

TileService::TileService(const Options& options)
    : cache_(options.cache_bytes),
      render_headers_(options.render_headers),
      reply_head_(options.reply_head),
      pool_(options.workers, options.max_queued) {}

CachedTilePtr TileService::Lookup(const TileKey& key, bool accepts_gzip) {
  const std::string cache_key = TileCacheKey(key);
  if (CachedTilePtr hit = LookupCanonical(cache_key, key.format, accepts_gzip)) return hit;
  // What LookupCanonical leaves to this: counting the miss, or (the client takes gzip and the
  // tile's gzip representation is not made yet) serving the identity and making the gzip.
  CachedTilePtr identity = cache_.Lookup(cache_key);
  if (identity && accepts_gzip && HasGzipRepresentation(key.format)) ScheduleGzip(key, identity);
  return identity;
}

CachedTilePtr TileService::LookupCanonical(std::string_view target, proto::Format format,
                                           bool accepts_gzip) {
  if (accepts_gzip && HasGzipRepresentation(format)) {
    // The gzip key spelt in a buffer of this thread's: no allocation per hit.
    thread_local std::string gzip_key;
    gzip_key.assign(target);
    gzip_key += kGzipKeySuffix;
    CachedTilePtr compressed = cache_.Lookup(gzip_key, /*count=*/false);
    if (!compressed) return nullptr;                                  // Lookup schedules its making
    CachedTilePtr identity = cache_.Lookup(target, /*count=*/false);  // kept as recent too
    CachedTilePtr hit = compressed->incompressible ? identity : compressed;
    if (hit) cache_.RecordHit();  // one lookup counted per request
    return hit;
  }
  CachedTilePtr hit = cache_.Lookup(target, /*count=*/false);
  if (hit) cache_.RecordHit();
  return hit;
}

void TileService::GetTile(const TileKey& key, bool accepts_gzip,
                          std::function<void(TileResult)> done) {
  if (CachedTilePtr hit = Lookup(key, accepts_gzip)) {
    done({Status::Ok(), std::move(hit), true});
    return;
  }
  GetTileAfterMiss(key, accepts_gzip, std::move(done));
}

void TileService::GetTileAfterMiss(const TileKey& key, bool accepts_gzip,
                                   std::function<void(TileResult)> done) {
  const std::string cache_key = TileCacheKey(key);
  const bool gzip = accepts_gzip && HasGzipRepresentation(key.format);
  {
    std::lock_guard lock(mutex_);
    if (auto it = in_flight_.find(cache_key); it != in_flight_.end()) {
      it->second.waiters.push_back(std::move(done));
      it->second.gzip_wanted |= gzip;
      return;
    }
    // A generation may have finished since the lookup above: it fills the cache under this lock.
    // (Not counted again: this request has had its miss.)
    if (CachedTilePtr hit = cache_.Lookup(cache_key, /*count=*/false)) {
      done({Status::Ok(), std::move(hit), true});
      return;
    }
    InFlight& flight = in_flight_[cache_key];
    flight.waiters.push_back(std::move(done));
    flight.gzip_wanted = gzip;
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
    const auto started = std::chrono::steady_clock::now();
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
    const auto micros = std::chrono::duration_cast<std::chrono::microseconds>(
                            std::chrono::steady_clock::now() - started)
                            .count();
    generations_.fetch_add(1, std::memory_order_relaxed);
    RecordGenerationTime(micros);
    auto cached = std::make_shared<CachedTile>();
    cached->generation_micros = micros;
    cached->facts = tile->facts;
    Store(key, *cached, std::string_view(bytes->data(), bytes->size()));  // into send memory
    result = {Status::Ok(), std::move(cached)};
  } catch (const std::bad_alloc&) {
    result = {Status::Unavailable("not enough memory to generate the tile"), nullptr};
  } catch (...) {
    result = {Status::Internal("tile generation failed"), nullptr};
  }
  const CachedTilePtr identity = result.tile;
  bool gzip_wanted = false;
  {
    std::lock_guard lock(mutex_);
    if (auto it = in_flight_.find(cache_key); it != in_flight_.end()) {
      gzip_wanted = it->second.gzip_wanted;
    }
  }
  Complete(cache_key, std::move(result));
  if (identity && gzip_wanted) ScheduleGzip(key, identity);
}

void TileService::Store(const TileKey& key, CachedTile& tile, std::string_view data) const {
  tile.bytes = data;  // what the headers describe (their Content-Length), until AssignBytes
  if (render_headers_) tile.header_lines = render_headers_(key, tile);
  tile.AssignBytes(data, reply_head_ ? reply_head_(key, tile) : std::string());
}

void TileService::RecordGenerationTime(int64_t micros) {
  std::lock_guard lock(times_mutex_);
  generation_times_.Observe(static_cast<double>(micros) * 1e-6);
}

Histogram TileService::generation_times() const {
  std::lock_guard lock(times_mutex_);
  return generation_times_;
}

void TileService::Complete(const std::string& cache_key, TileResult result) {
  std::vector<Waiter> waiters;
  {
    std::lock_guard lock(mutex_);
    if (result.status.ok()) cache_.Insert(cache_key, result.tile);
    auto it = in_flight_.find(cache_key);
    if (it != in_flight_.end()) {
      waiters = std::move(it->second.waiters);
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

void TileService::ScheduleGzip(const TileKey& key, CachedTilePtr identity) {
  const std::string gzip_key = GzipCacheKey(TileCacheKey(key));
  {
    std::lock_guard lock(mutex_);
    if (!gzip_in_flight_.insert(gzip_key).second) return;
  }
  const bool queued = pool_.TrySubmit([this, key, identity, gzip_key] {
    try {
      auto compressed = std::make_shared<CachedTile>();
      compressed->facts = identity->facts;
      compressed->gzip = true;
      std::string gz = Gzip(identity->bytes);
      // Worth a Content-Encoding only if it saves at least 1 %: range-coded fpt tiles barely
      // compress (docs/benchmarks.md), and the client's inflate is not free either.
      if (gz.empty() || gz.size() + identity->bytes.size() / 100 >= identity->bytes.size()) {
        compressed->incompressible = true;
      } else {
        Store(key, *compressed, gz);
      }
      cache_.Insert(gzip_key, std::move(compressed));
    } catch (...) {
      // Out of memory: the identity representation serves; a later request tries again.
    }
    std::lock_guard lock(mutex_);
    gzip_in_flight_.erase(gzip_key);
  });
  if (!queued) {
    std::lock_guard lock(mutex_);
    gzip_in_flight_.erase(gzip_key);  // the pool is busy: a later request tries again
  }
}

std::shared_ptr<TileService::PlanetSlot> TileService::SlotFor(const PlanetKey& key) {
  auto& slot = planets_[PlanetId(key)];
  if (!slot) {
    if (planets_.size() > kMaxPlanets) {
      // Slots in use stay alive through their holders' references.
      planets_.clear();
      return planets_[PlanetId(key)] = std::make_shared<PlanetSlot>();
    }
    slot = std::make_shared<PlanetSlot>();
  }
  return slot;
}

StatusOr<proto::PlanetInfo> TileService::PlanetInfoFor(const PlanetKey& key) {
  std::shared_ptr<PlanetSlot> slot;
  {
    std::lock_guard lock(planets_mutex_);
    slot = SlotFor(key);
    if (slot->info) return *slot->info;
  }
  // One thread measures; the others wait here for its result rather than measuring too.
  std::lock_guard measuring(slot->measuring);
  {
    std::lock_guard lock(planets_mutex_);
    if (slot->info) return *slot->info;
  }
  measurements_.fetch_add(1, std::memory_order_relaxed);
  auto info = proto::MakePlanetInfo(key.params, key.water_fraction);
  if (info.ok()) {
    std::lock_guard lock(planets_mutex_);
    slot->info = *info;
  }
  return info;
}

void TileService::GetPlanet(const PlanetKey& key,
                            std::function<void(StatusOr<proto::PlanetInfo>)> done) {
  std::shared_ptr<PlanetSlot> slot;
  std::optional<proto::PlanetInfo> known;
  {
    std::lock_guard lock(planets_mutex_);
    slot = SlotFor(key);
    known = slot->info;
    if (!known) {
      slot->waiters.push_back(std::move(done));
      if (slot->waiters.size() > 1) return;  // the first waiter's measurement answers this one
    }
  }
  if (known) {
    done(*known);
    return;
  }
  auto answer_all = [this, slot](const StatusOr<proto::PlanetInfo>& info) {
    std::vector<PlanetWaiter> waiters;
    {
      std::lock_guard lock(planets_mutex_);
      waiters.swap(slot->waiters);
    }
    for (PlanetWaiter& waiter : waiters) {
      try {
        waiter(info);
      } catch (...) {
        // Each waiter answers its own failures; the others still get theirs.
      }
    }
  };
  const bool queued = pool_.TrySubmit([this, key, answer_all] {
    StatusOr<proto::PlanetInfo> info = Status::Internal("planet measurement failed");
    try {
      info = PlanetInfoFor(key);
    } catch (...) {
    }
    answer_all(info);
  });
  if (!queued) answer_all(Status::Unavailable("the server is busy; retry shortly"));
}

}  // namespace planet::server
