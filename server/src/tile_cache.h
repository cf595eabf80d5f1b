// A byte-bounded, sharded LRU cache of encoded tiles.
//
// Keys are TileCacheKey strings; values are immutable and shared, so a hit hands out a reference
// to the very bytes (no copy) while eviction may drop the cache's own reference at any time.
// Each shard has its own mutex and an equal share of the byte budget; the shard is chosen by a
// hash of the key, so concurrent requests for different tiles rarely contend.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "planet/proto/tile.h"
#include "send_memory.h"

namespace planet::server {

// One representation of a tile: its bytes and facts, and the text its user keeps with them (the
// HTTP reply's header lines, rendered once when the representation enters the cache, so that a
// hit writes precomputed headers and shared bytes).
struct CachedTile {
  CachedTile() = default;
  CachedTile(const CachedTile&) = delete;  // `bytes` views the tile's own storage
  CachedTile& operator=(const CachedTile&) = delete;

  // The encoded tile, or its gzip for a gzip representation: a view of `storage`, in send
  // memory (send_memory.h), set by AssignBytes.
  std::string_view bytes;
  // The whole reply most requests for the representation get, its head then `bytes`, when the
  // head is kept (AssignBytes): it starts a page-aligned block, so that it lies in its pages as
  // in a file holding just that reply. Empty when no head is kept.
  std::string_view reply;
  // The block `reply` (or `bytes`, when no head is kept) starts.
  SendBytes storage;
  // Where `bytes` are in send memory's file, for replies sent by reference (file_write.h); set
  // by AssignBytes (nullopt: sent by copying).
  std::optional<SendMemory::FileRange> file;
  proto::TileFacts facts;
  bool gzip = false;  // the gzip representation (bytes are the tile's gzip)
  // Made by TileService::Options::render_headers: "Content-Type: ...\r\n..." (reply_headers.h).
  std::string header_lines;
  // A gzip representation that did not pay (the tile barely compresses): kept, empty, so that
  // gzip is tried once per tile; the identity representation is served instead.
  bool incompressible = false;
  // How long the generation (build and encode) of this tile took, in microseconds; 0 for a gzip
  // representation. For the request log and the generation-time histogram.
  int64_t generation_micros = 0;
  // Copies `data` into send memory, `head` (a reply head, or nothing) before it at the start of
  // a page-aligned block, and sets `bytes`, `file`, and with a head `reply`.
  void AssignBytes(std::string_view data, std::string_view head = {}) {
    storage.assign(head.data(), head.size());
    storage.append(data.data(), data.size());
    bytes = std::string_view(storage).substr(head.size());
    file = SendMemory::Global().FileOf(bytes.data(), bytes.size());
    reply = head.empty() ? std::string_view() : std::string_view(storage);
  }
  // Where `reply` is in send memory's file: its head's length before `file` (nullopt without a
  // kept head or a file).
  std::optional<SendMemory::FileRange> reply_file() const {
    if (reply.empty() || !file) return std::nullopt;
    return SendMemory::FileRange{file->fd, file->offset - (reply.size() - bytes.size())};
  }
  // What the entry costs the budget: its block (bytes and any kept head), its header lines, a
  // fixed overhead.
  size_t cost() const {
    return (storage.empty() ? 0 : SendMemory::BlockSize(storage.size() + 1)) + header_lines.size() +
           256;
  }
};
using CachedTilePtr = std::shared_ptr<const CachedTile>;

class TileCache {
 public:
  struct Stats {
    uint64_t hits = 0, misses = 0, evictions = 0;
    size_t bytes = 0, entries = 0;
  };

  // max_bytes == 0 disables caching (every lookup misses). Precondition: shards >= 1.
  explicit TileCache(size_t max_bytes, int shards = 16);

  // The entry, now the most recently used; nullptr on a miss. `count`: whether the lookup counts
  // in the hit and miss statistics (false for a re-check after a counted miss).
  CachedTilePtr Lookup(std::string_view key, bool count = true);
  // Inserts or replaces, then evicts least recently used entries of the shard until it fits.
  // An entry larger than a shard's budget is not cached.
  void Insert(const std::string& key, CachedTilePtr value);
  // Counts a hit that uncounted lookups served (a tile's gzip representation).
  void RecordHit() { hits_.fetch_add(1, std::memory_order_relaxed); }

  Stats stats() const;
  size_t max_bytes() const { return max_bytes_; }

 private:
  // Lookups by string_view, with no key string made (the hit path's target is a view).
  struct KeyHash {
    using is_transparent = void;
    size_t operator()(std::string_view key) const { return std::hash<std::string_view>{}(key); }
  };
  struct Shard {
    std::mutex mutex;
    std::list<std::pair<std::string, CachedTilePtr>> lru;  // front: most recent
    std::unordered_map<std::string, decltype(lru)::iterator, KeyHash, std::equal_to<>> index;
    size_t bytes = 0;
  };
  Shard& ShardFor(std::string_view key);

  const size_t max_bytes_;
  const size_t shard_budget_;
  std::vector<std::unique_ptr<Shard>> shards_;
  std::atomic<uint64_t> hits_{0}, misses_{0}, evictions_{0};
};

}  // namespace planet::server
