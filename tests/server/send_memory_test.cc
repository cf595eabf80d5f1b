// SendMemory on its own: size classes, reuse of freed blocks (fresh pages when file backed),
// the file ranges for sendfile, the bound on kept free memory,
// pre-touched reserves, own mappings for large blocks, SendBytes, and concurrent use.
#include "send_memory.h"

#include <gtest/gtest.h>
#include <sys/sendfile.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace planet::server {
namespace {

TEST(SendMemory, BlockSizeIsAtLeastTheRequestAndWastesAtMostAPageOrAQuarter) {
  size_t previous = 0;
  for (size_t size = 1; size <= SendMemory::kMaxPooled + 3 * SendMemory::kPage;
       size += size < 100'000 ? 997 : size / 7) {
    const size_t block = SendMemory::BlockSize(size);
    ASSERT_GE(block, size);
    ASSERT_EQ(block % SendMemory::kPage, 0u) << size;
    ASSERT_LE(block, std::max(size + SendMemory::kPage - 1, size + size / 4)) << size;
    ASSERT_GE(block, previous) << size;  // monotonic
    previous = block;
  }
  EXPECT_EQ(SendMemory::BlockSize(1), SendMemory::kPage);
  EXPECT_EQ(SendMemory::BlockSize(SendMemory::kPage), SendMemory::kPage);
  EXPECT_EQ(SendMemory::BlockSize(SendMemory::kPage + 1), 2 * SendMemory::kPage);
}

TEST(SendMemory, AFreedBlockIsReusedForTheSameClass) {
  SendMemory pool(SendMemory::Backing::kAnonymous);
  void* a = pool.Allocate(5000);
  std::memset(a, 1, 5000);
  pool.Free(a, 5000);
  void* b = pool.Allocate(6000);  // same class (two pages)
  EXPECT_EQ(a, b);
  void* c = pool.Allocate(5000);  // the class's free list is empty again: a new block
  EXPECT_NE(c, b);
  pool.Free(b, 6000);
  pool.Free(c, 5000);
  const SendMemory::Stats s = pool.stats();
  EXPECT_EQ(s.in_use, 0u);
  EXPECT_EQ(s.free_warm, 2 * 2 * SendMemory::kPage);
}

TEST(SendMemory, AFreedFileBackedBlockIsReusedWithFreshPages) {
  SendMemory pool;
  ASSERT_TRUE(pool.file_backed());
  auto* a = static_cast<char*>(pool.Allocate(5000));
  std::memset(a, 1, 5000);
  pool.Free(a, 5000);
  EXPECT_EQ(pool.stats().free_warm, 0u);  // sent-from pages are not kept
  EXPECT_EQ(pool.stats().free_cold, 2 * SendMemory::kPage);
  auto* b = static_cast<char*>(pool.Allocate(6000));  // same class (two pages)
  EXPECT_EQ(a, b);
  EXPECT_EQ(b[0], 0);  // fresh pages
  EXPECT_EQ(b[4999], 0);
  pool.Free(b, 6000);
}

TEST(SendMemory, FileOfNamesTheBytesOfABlockInThePoolsFile) {
  SendMemory pool;
  ASSERT_TRUE(pool.file_backed());
  for (size_t size : {size_t{100}, size_t{70'000}, size_t{3} << 20, SendMemory::kMaxPooled + 1}) {
    SCOPED_TRACE(size);
    auto* p = static_cast<char*>(pool.Allocate(size));
    for (size_t i = 0; i < size; i += 997) p[i] = static_cast<char>('a' + i % 26);
    p[size - 1] = 'z';
    const auto file = pool.FileOf(p + 1, size - 1);
    ASSERT_TRUE(file.has_value());
    std::string read(size - 1, '\0');
    ASSERT_EQ(pread(file->fd, read.data(), read.size(), static_cast<off_t>(file->offset)),
              static_cast<ssize_t>(read.size()));
    EXPECT_EQ(read, std::string_view(p + 1, size - 1));
    pool.Free(p, size);
  }
  int on_stack = 0;
  EXPECT_FALSE(pool.FileOf(&on_stack, sizeof on_stack).has_value());
  SendMemory anonymous(SendMemory::Backing::kAnonymous);
  void* q = anonymous.Allocate(100);
  EXPECT_FALSE(anonymous.FileOf(q, 100).has_value());
  anonymous.Free(q, 100);
}

// The reason freed file-backed blocks get fresh pages: bytes handed to sendfile(2) are still
// referenced, not copied, after the call returns (here by a pipe, as by a socket's queue).
TEST(SendMemory, BytesSentFromABlockAreNotChangedByTheBlocksNextUse) {
  SendMemory pool;
  ASSERT_TRUE(pool.file_backed());
  const size_t size = 8 * SendMemory::kPage;
  auto* a = static_cast<char*>(pool.Allocate(size));
  std::memset(a, 'A', size);
  const auto file = pool.FileOf(a, size);
  ASSERT_TRUE(file.has_value());
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  off_t offset = static_cast<off_t>(file->offset);
  ASSERT_EQ(sendfile(fds[1], file->fd, &offset, size), static_cast<ssize_t>(size));
  pool.Free(a, size);
  auto* b = static_cast<char*>(pool.Allocate(size));
  ASSERT_EQ(a, b);  // the same block, written again
  std::memset(b, 'B', size);
  std::string received(size, '\0');
  size_t got = 0;
  while (got < size) {
    const ssize_t n = read(fds[0], received.data() + got, size - got);
    ASSERT_GT(n, 0);
    got += static_cast<size_t>(n);
  }
  EXPECT_EQ(received, std::string(size, 'A'));
  close(fds[0]);
  close(fds[1]);
  pool.Free(b, size);
}

TEST(SendMemory, BlocksDoNotOverlap) {
  SendMemory pool;
  std::vector<std::pair<char*, size_t>> blocks;
  for (size_t i = 0; i < 300; ++i) {
    const size_t size = 1 + (i * 7919) % (3 << 20);  // up to 3 MiB: regions and own mappings
    auto* p = static_cast<char*>(pool.Allocate(size));
    std::memset(p, static_cast<int>(i & 0xff), size);
    blocks.emplace_back(p, size);
  }
  for (size_t i = 0; i < blocks.size(); ++i) {
    const auto [p, size] = blocks[i];
    // Every byte still holds what its own block's writer put there.
    for (size_t k = 0; k < size; k += 509) {
      ASSERT_EQ(static_cast<unsigned char>(p[k]), i & 0xff) << i;
    }
    ASSERT_EQ(static_cast<unsigned char>(p[size - 1]), i & 0xff) << i;
  }
  for (const auto& [p, size] : blocks) pool.Free(p, size);
  EXPECT_EQ(pool.stats().in_use, 0u);
}

TEST(SendMemory, KeepsAtMostTheBoundOfFreeMemoryTouched) {
  SendMemory pool;
  const size_t size = 600 << 10;
  const size_t block = SendMemory::BlockSize(size);
  const size_t n = SendMemory::kMaxWarmFreeBytes / block + 8;
  std::vector<void*> blocks;
  for (size_t i = 0; i < n; ++i) blocks.push_back(pool.Allocate(size));
  for (void* p : blocks) pool.Free(p, size);
  const SendMemory::Stats s = pool.stats();
  EXPECT_LE(s.free_warm, SendMemory::kMaxWarmFreeBytes);
  EXPECT_GT(s.free_cold, 0u);
  // The freed blocks, and the ends of regions too short for the next block.
  EXPECT_GE(s.free_warm + s.free_cold, n * block);
  EXPECT_LT(s.free_warm + s.free_cold, n * block + s.mapped / SendMemory::kRegionBytes * block);
  // A cold block is still usable memory.
  auto* p = static_cast<char*>(pool.Allocate(size));
  std::memset(p, 7, size);
  EXPECT_EQ(p[size - 1], 7);
  pool.Free(p, size);
}

TEST(SendMemory, ReserveTouchesWhatIsMissingOnlyAndServesAllocations) {
  SendMemory pool;
  pool.Reserve(1);
  const SendMemory::Stats first = pool.stats();
  EXPECT_EQ(first.touched, SendMemory::kRegionBytes);
  EXPECT_EQ(first.mapped, SendMemory::kRegionBytes);
  pool.Reserve(SendMemory::kRegionBytes);  // already there
  EXPECT_EQ(pool.stats().mapped, first.mapped);
  // Allocations come from the reserved region: nothing more is mapped.
  std::vector<void*> blocks;
  for (int i = 0; i < 100; ++i) blocks.push_back(pool.Allocate(50'000));
  EXPECT_EQ(pool.stats().mapped, first.mapped);
  for (void* p : blocks) pool.Free(p, 50'000);
}

// Waits (up to 10 s) for the pool's background thread to reach `touched` bytes.
bool TouchedReaches(const SendMemory& pool, size_t touched) {
  for (int i = 0; i < 1000 && pool.stats().touched < touched; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pool.stats().touched >= touched;
}

TEST(SendMemory, KeepReadyTouchesAnotherRegionWhenOneIsTakenUpToTheLimit) {
  SendMemory pool;
  const size_t region = SendMemory::kRegionBytes;
  pool.KeepReady(region, 3 * region);
  ASSERT_TRUE(TouchedReaches(pool, region));  // one ready region at once
  EXPECT_EQ(pool.stats().mapped, region);
  // Carving takes it (the first region); another is touched in the background.
  std::vector<void*> blocks;
  const size_t size = 1 << 20;
  blocks.push_back(pool.Allocate(size));
  ASSERT_TRUE(TouchedReaches(pool, 2 * region));
  // Using up the first region (16 such blocks) takes the second, and the third is touched.
  for (int i = 0; i < 16; ++i) blocks.push_back(pool.Allocate(size));
  ASSERT_TRUE(TouchedReaches(pool, 3 * region));
  // Using up the second takes the third; a fourth would pass the limit.
  for (int i = 0; i < 16; ++i) blocks.push_back(pool.Allocate(size));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(pool.stats().touched, 3 * region);
  EXPECT_EQ(pool.stats().mapped, 3 * region);
  for (void* p : blocks) pool.Free(p, size);
}

TEST(SendMemory, LargeRequestsGetTheirOwnMappingAndReturnIt) {
  SendMemory pool;
  const size_t size = SendMemory::kMaxPooled + 12345;
  auto* p = static_cast<char*>(pool.Allocate(size));
  p[0] = 1;
  p[size - 1] = 2;
  EXPECT_GE(pool.stats().mapped, size);
  pool.Free(p, size);
  EXPECT_EQ(pool.stats().mapped, 0u);
  EXPECT_EQ(pool.stats().in_use, 0u);
}

TEST(SendMemory, SendBytesIsAStringInTheGlobalPool) {
  const size_t before = SendMemory::Global().stats().in_use;
  {
    SendBytes bytes;
    bytes.assign(100'000, 'q');
    EXPECT_EQ(bytes.size(), 100'000u);
    EXPECT_EQ(std::string_view(bytes), std::string(100'000, 'q'));
    EXPECT_EQ(SendMemory::Global().stats().in_use, before + SendMemory::BlockSize(100'001));
    SendBytes copy = bytes;
    EXPECT_EQ(copy, bytes);
  }
  EXPECT_EQ(SendMemory::Global().stats().in_use, before);
}

TEST(SendMemory, ConcurrentUseHandsOutDistinctBlocks) {
  SendMemory pool;
  std::vector<std::thread> threads;
  std::vector<std::vector<void*>> seen(4);
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 2000; ++i) {
        const size_t size = 1 + static_cast<size_t>((i * 31 + t) % 70'000);
        auto* p = static_cast<unsigned char*>(pool.Allocate(size));
        p[0] = static_cast<unsigned char>(t);
        p[size - 1] = static_cast<unsigned char>(t);
        if (i % 3 == 0) {
          seen[t].push_back(p);  // kept: must not be handed out again
          seen[t].push_back(reinterpret_cast<void*>(size));
        } else {
          EXPECT_EQ(p[0], t);
          EXPECT_EQ(p[size - 1], t);
          pool.Free(p, size);
        }
      }
    });
  }
  for (auto& thread : threads) thread.join();
  std::set<void*> kept;
  for (int t = 0; t < 4; ++t) {
    for (size_t i = 0; i < seen[t].size(); i += 2) {
      EXPECT_TRUE(kept.insert(seen[t][i]).second);
      const auto size = reinterpret_cast<size_t>(seen[t][i + 1]);
      EXPECT_EQ(static_cast<unsigned char*>(seen[t][i])[0], t);
      pool.Free(seen[t][i], size);
    }
  }
  EXPECT_EQ(pool.stats().in_use, 0u);
}

}  // namespace
}  // namespace planet::server
