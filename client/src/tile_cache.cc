// TileCache: an LRU list beside a hash map, bounded in bytes.
#include "planet/client/tile_cache.h"

#include <utility>

namespace planet::client {

size_t TileCache::TileBytes(const proto::DecodedTile& tile) {
  return sizeof(proto::DecodedTile) + tile.positions.size() * sizeof(tile.positions[0]) +
         tile.normals.size() * sizeof(tile.normals[0]) + tile.heights.size() * sizeof(double) +
         tile.morph_heights.size() * sizeof(double) + tile.colors.size() * sizeof(tile.colors[0]) +
         tile.triangles.size() * sizeof(tile.triangles[0]) + 128;
}

void TileCache::Put(const TileKey& key, TilePtr tile, bool pinned) {
  auto it = entries_.find(key);
  if (it != entries_.end()) {
    bytes_ -= it->second.bytes;
    lru_.erase(it->second.lru);
    entries_.erase(it);
  }
  Entry entry;
  entry.bytes = TileBytes(*tile);
  entry.tile = std::move(tile);
  entry.pinned = pinned;
  lru_.push_front(key);
  entry.lru = lru_.begin();
  bytes_ += entry.bytes;
  entries_.emplace(key, std::move(entry));
  EvictToBudget();
}

TilePtr TileCache::Get(const TileKey& key) {
  auto it = entries_.find(key);
  if (it == entries_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second.lru);
  return it->second.tile;
}

void TileCache::EvictToBudget() {
  // From the least recently used end; pinned entries are skipped (they never count as evictable).
  auto it = lru_.end();
  while (bytes_ > max_bytes_ && it != lru_.begin()) {
    --it;
    auto entry = entries_.find(*it);
    if (entry->second.pinned) continue;
    bytes_ -= entry->second.bytes;
    ++evictions_;
    it = lru_.erase(it);
    entries_.erase(entry);
  }
}

}  // namespace planet::client
