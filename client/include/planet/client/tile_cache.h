// The client's tile cache: decoded tiles (proto::Decode results), keyed by (path, depth, format,
// skirts), bounded in bytes with least-recently-used eviction. Pinned entries (the coarse base
// every drawn cut falls back on) are never evicted. Not thread-safe: the Client uses it from the
// thread that calls Client::Update.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <unordered_map>

#include "planet/generator/path.h"
#include "planet/proto/tile.h"

namespace planet::client {

using generator::Path;
using generator::Status;
using generator::StatusOr;
using TilePtr = std::shared_ptr<const proto::DecodedTile>;

struct TileKey {
  Path path;
  int depth = 5;
  proto::Format format = proto::Format::kFpt;
  bool skirts = true;
  friend bool operator==(const TileKey&, const TileKey&) = default;
};

struct TileKeyHash {
  size_t operator()(const TileKey& key) const noexcept {
    return std::hash<Path>()(key.path) ^
           (static_cast<size_t>(key.depth) * 0x9e3779b1u + static_cast<size_t>(key.format) * 131 +
            (key.skirts ? 7 : 0));
  }
};

class TileCache {
 public:
  // Preconditions: max_bytes > 0.
  explicit TileCache(size_t max_bytes) : max_bytes_(max_bytes) {}

  // The memory a decoded tile holds (its vectors' elements plus a fixed overhead): what it costs
  // the budget.
  static size_t TileBytes(const proto::DecodedTile& tile);

  // Inserts or replaces the tile of `key`, as the most recently used, then evicts the least
  // recently used unpinned entries until the cache is within its budget (which may evict the new
  // entry itself if it alone exceeds the budget, unless pinned). Precondition: tile != nullptr.
  void Put(const TileKey& key, TilePtr tile, bool pinned = false);

  // The tile of `key` (and marks it most recently used), or nullptr.
  TilePtr Get(const TileKey& key);
  // Whether `key` is cached, without touching its recency.
  bool Contains(const TileKey& key) const { return entries_.count(key) != 0; }

  size_t bytes() const { return bytes_; }
  size_t size() const { return entries_.size(); }
  size_t max_bytes() const { return max_bytes_; }
  uint64_t evictions() const { return evictions_; }

 private:
  struct Entry {
    TilePtr tile;
    size_t bytes = 0;
    bool pinned = false;
    std::list<TileKey>::iterator lru;  // position in lru_ (front: most recent)
  };
  void EvictToBudget();

  size_t max_bytes_;
  size_t bytes_ = 0;
  uint64_t evictions_ = 0;
  std::list<TileKey> lru_;
  std::unordered_map<TileKey, Entry, TileKeyHash> entries_;
};

}  // namespace planet::client
