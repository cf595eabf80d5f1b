#include "tile_cache.h"

#include <cassert>
#include <functional>

namespace planet::server {

TileCache::TileCache(size_t max_bytes, int shards)
    : max_bytes_(max_bytes), shard_budget_(max_bytes / static_cast<size_t>(shards)) {
  assert(shards >= 1);
  for (int i = 0; i < shards; ++i) shards_.push_back(std::make_unique<Shard>());
}

TileCache::Shard& TileCache::ShardFor(std::string_view key) {
  return *shards_[std::hash<std::string_view>{}(key) % shards_.size()];
}

CachedTilePtr TileCache::Lookup(std::string_view key, bool count) {
  Shard& shard = ShardFor(key);
  std::lock_guard lock(shard.mutex);
  const auto it = shard.index.find(key);
  if (it == shard.index.end()) {
    if (count) misses_.fetch_add(1, std::memory_order_relaxed);
    return nullptr;
  }
  shard.lru.splice(shard.lru.begin(), shard.lru, it->second);
  if (count) hits_.fetch_add(1, std::memory_order_relaxed);
  return it->second->second;
}

void TileCache::Insert(const std::string& key, CachedTilePtr value) {
  if (value == nullptr || value->cost() > shard_budget_) return;
  Shard& shard = ShardFor(key);
  std::lock_guard lock(shard.mutex);
  if (const auto it = shard.index.find(key); it != shard.index.end()) {
    shard.bytes -= it->second->second->cost();
    shard.lru.erase(it->second);
    shard.index.erase(it);
  }
  shard.bytes += value->cost();
  shard.lru.emplace_front(key, std::move(value));
  shard.index.emplace(key, shard.lru.begin());
  while (shard.bytes > shard_budget_) {
    auto& [old_key, old_value] = shard.lru.back();
    shard.bytes -= old_value->cost();
    shard.index.erase(old_key);
    shard.lru.pop_back();
    evictions_.fetch_add(1, std::memory_order_relaxed);
  }
}

TileCache::Stats TileCache::stats() const {
  Stats s;
  s.hits = hits_.load(std::memory_order_relaxed);
  s.misses = misses_.load(std::memory_order_relaxed);
  s.evictions = evictions_.load(std::memory_order_relaxed);
  for (const auto& shard : shards_) {
    std::lock_guard lock(shard->mutex);
    s.bytes += shard->bytes;
    s.entries += shard->index.size();
  }
  return s;
}

}  // namespace planet::server
