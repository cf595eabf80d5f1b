// TileCache on its own: LRU order, the byte bound, eviction counts, oversize entries, and a
// concurrency smoke test.
#include "tile_cache.h"

#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

namespace planet::server {
namespace {

const size_t kOverhead = CachedTile{}.cost();  // the fixed cost of an empty entry

CachedTilePtr Entry(size_t bytes, char fill = 'x') {
  auto tile = std::make_shared<CachedTile>();
  tile->AssignBytes(std::string(bytes, fill));
  return tile;
}

TEST(TileCache, MissesThenHitsTheSameBytes) {
  TileCache cache(1 << 20);
  EXPECT_EQ(cache.Lookup("a"), nullptr);
  const CachedTilePtr a = Entry(100);
  cache.Insert("a", a);
  EXPECT_EQ(cache.Lookup("a"), a);  // the very object: no copy
  EXPECT_EQ(cache.Lookup("b"), nullptr);
  const TileCache::Stats s = cache.stats();
  EXPECT_EQ(s.hits, 1u);
  EXPECT_EQ(s.misses, 2u);
  EXPECT_EQ(s.entries, 1u);
  EXPECT_EQ(s.bytes, a->cost());
  EXPECT_EQ(s.evictions, 0u);
}

TEST(CachedTile, AKeptHeadStartsAPageAndTheBytesFollowItInMemoryAndFile) {
  const std::string data(100'000, 'q');
  for (size_t head_size :
       {size_t{1}, size_t{587}, SendMemory::kPage - 1, SendMemory::kPage, SendMemory::kPage + 3}) {
    SCOPED_TRACE(head_size);
    const std::string head(head_size, 'h');
    CachedTile tile;
    tile.AssignBytes(data, head);
    EXPECT_EQ(tile.bytes, data);
    EXPECT_EQ(tile.reply, head + data);
    EXPECT_EQ(tile.bytes.data(), tile.reply.data() + head_size);  // one range, not two copies
    EXPECT_EQ(reinterpret_cast<uintptr_t>(tile.reply.data()) % SendMemory::kPage, 0u);
    ASSERT_TRUE(tile.reply_file().has_value());  // the pool is a memfd on Linux
    ASSERT_TRUE(tile.file.has_value());
    EXPECT_EQ(tile.reply_file()->offset % SendMemory::kPage, 0u);
    EXPECT_EQ(tile.file->offset, tile.reply_file()->offset + head_size);
    EXPECT_EQ(tile.cost(), SendMemory::BlockSize(head_size + data.size() + 1) + 256);
  }
}

TEST(CachedTile, WithoutAHeadTheBytesStartAPageAndThereIsNoReply) {
  const std::string data(100'000, 'q');
  CachedTile tile;
  tile.AssignBytes(data);
  EXPECT_EQ(tile.bytes, data);
  EXPECT_TRUE(tile.reply.empty());
  EXPECT_FALSE(tile.reply_file().has_value());
  EXPECT_EQ(reinterpret_cast<uintptr_t>(tile.bytes.data()) % SendMemory::kPage, 0u);
  ASSERT_TRUE(tile.file.has_value());
  EXPECT_EQ(tile.file->offset % SendMemory::kPage, 0u);
}

TEST(TileCache, CostCountsTheBytesBlockAndHeaderLines) {
  auto tile = std::make_shared<CachedTile>();
  tile->AssignBytes(std::string(1000, 'b'));
  tile->header_lines.assign(300, 'h');
  // The bytes cost the send-memory block they occupy (a page here), not their length.
  EXPECT_EQ(tile->cost(), SendMemory::kPage + 300 + kOverhead);
  TileCache cache(1 << 20, 1);
  cache.Insert("k", tile);
  EXPECT_EQ(cache.stats().bytes, SendMemory::kPage + 300 + kOverhead);
}

TEST(TileCache, EvictsTheLeastRecentlyUsed) {
  const size_t cost = Entry(1000)->cost();
  TileCache cache(3 * cost, /*shards=*/1);
  cache.Insert("a", Entry(1000));
  cache.Insert("b", Entry(1000));
  cache.Insert("c", Entry(1000));
  ASSERT_NE(cache.Lookup("a"), nullptr);  // a is now the most recent; b the least
  cache.Insert("d", Entry(1000));
  EXPECT_EQ(cache.Lookup("b"), nullptr);
  EXPECT_NE(cache.Lookup("a"), nullptr);
  EXPECT_NE(cache.Lookup("c"), nullptr);
  EXPECT_NE(cache.Lookup("d"), nullptr);
  EXPECT_EQ(cache.stats().evictions, 1u);
  EXPECT_EQ(cache.stats().entries, 3u);
  EXPECT_EQ(cache.stats().bytes, 3 * cost);
}

TEST(TileCache, StaysWithinItsByteBound) {
  const size_t budget = 64 * 1024;
  TileCache cache(budget, 4);
  uint64_t inserted = 0;
  for (int i = 0; i < 500; ++i) {
    cache.Insert("tile" + std::to_string(i), Entry(100 + static_cast<size_t>(i % 7) * 900));
    ++inserted;
    const TileCache::Stats s = cache.stats();
    ASSERT_LE(s.bytes, budget);
    EXPECT_EQ(s.entries + s.evictions, inserted);
  }
  EXPECT_GT(cache.stats().evictions, 0u);
}

TEST(TileCache, ReplacingAKeyIsNotAnEviction) {
  TileCache cache(1 << 20, 1);
  cache.Insert("k", Entry(100, 'a'));
  const CachedTilePtr second = Entry(2000, 'b');
  cache.Insert("k", second);
  EXPECT_EQ(cache.Lookup("k"), second);
  const TileCache::Stats s = cache.stats();
  EXPECT_EQ(s.entries, 1u);
  EXPECT_EQ(s.bytes, second->cost());
  EXPECT_EQ(s.evictions, 0u);
}

TEST(TileCache, DoesNotCacheEntriesLargerThanAShard) {
  const size_t shard = SendMemory::kPage + kOverhead;
  TileCache cache(16 * shard, 16);
  cache.Insert("big", Entry(SendMemory::kPage));  // with the string's terminator: two pages
  EXPECT_EQ(cache.Lookup("big"), nullptr);
  cache.Insert("fits", Entry(SendMemory::kPage - 1));  // exactly a shard's budget
  EXPECT_NE(cache.Lookup("fits"), nullptr);
  const TileCache::Stats s = cache.stats();
  EXPECT_EQ(s.entries, 1u);
  EXPECT_EQ(s.evictions, 0u);  // refused, not inserted and evicted
  cache.Insert("null", nullptr);
  EXPECT_EQ(cache.stats().entries, 1u);
}

TEST(TileCache, ZeroBytesDisablesCaching) {
  TileCache cache(0);
  cache.Insert("a", Entry(1));
  EXPECT_EQ(cache.Lookup("a"), nullptr);
  EXPECT_EQ(cache.stats().entries, 0u);
  EXPECT_EQ(cache.stats().bytes, 0u);
}

TEST(TileCache, EvictedEntriesStayValidForTheirHolders) {
  TileCache cache(Entry(10)->cost(), 1);
  cache.Insert("a", Entry(10, 'a'));
  const CachedTilePtr held = cache.Lookup("a");
  cache.Insert("b", Entry(10, 'b'));
  EXPECT_EQ(cache.Lookup("a"), nullptr);
  ASSERT_NE(held, nullptr);
  EXPECT_EQ(std::string_view(held->bytes), std::string(10, 'a'));
}

TEST(TileCache, ConcurrentUseKeepsItsInvariants) {
  // Room for about 240 of the 400 keys (each costs a page of send memory plus the overhead): the
  // threads both hit and evict.
  const size_t budget = 1024 * 1024;
  TileCache cache(budget);
  std::atomic<uint64_t> lookups{0}, inserts{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 3000; ++i) {
        const std::string key = std::string("k").append(std::to_string((i * 7 + t) % 400));
        if (CachedTilePtr hit = cache.Lookup(key)) {
          // Every entry of a key has the same contents: its key's length in bytes, filled 'x'.
          EXPECT_EQ(std::string_view(hit->bytes), std::string(key.size() * 100, 'x'));
        } else {
          cache.Insert(key, Entry(key.size() * 100));
          inserts.fetch_add(1);
        }
        lookups.fetch_add(1);
      }
    });
  }
  for (std::thread& t : threads) t.join();
  const TileCache::Stats s = cache.stats();
  EXPECT_EQ(s.hits + s.misses, lookups.load());
  EXPECT_EQ(s.misses, inserts.load());
  EXPECT_LE(s.bytes, budget);
  EXPECT_LE(s.entries, 400u);
  EXPECT_GT(s.hits, 0u);
  EXPECT_GT(s.evictions, 0u);
}

}  // namespace
}  // namespace planet::server
