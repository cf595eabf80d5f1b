// Memory for the bytes the server sends from its cache (tile bodies), kept apart from the heap
// and reused.
//
// Tile bodies live in blocks that are recycled from tile to tile and, at start, pre-touched by the
// kernel (Reserve), and later kept that way on a thread of the pool's own (KeepReady), so a cold
// tile's first write is as cheap as a cached one's. Why: docs/benchmarks.md "Server" (send memory).
//
// Blocks come in size classes (whole pages up to 64 KiB, then four classes per doubling up to
// 16 MiB: at most one page or a quarter wasted); a freed block goes to its class's free list.
// Free blocks kept touched are bounded (kMaxWarmFreeBytes); past that a freed block's pages are
// given back to the system (it stays on the list, "cold", and is reused like fresh memory).
// Requests over 16 MiB get their own mapping, returned when freed. Thread-safe.
//
// The memory is one memfd's pages, mapped shared (Backing::kSharedFile), so that a block can be
// sent with sendfile(2) from the very pages it was written to, with no copy into the socket
// (FileOf): how nginx sends files from the page cache. A socket may hold such pages after the
// send has returned (loopback and any queue keep references to them), so a freed block's pages
// are given back at once (MADV_REMOVE) and the block's next user gets fresh pages: bytes once
// sent are never rewritten in place. Only blocks never freed since they were touched count as
// warm then. Without memfd (or with Backing::kAnonymous) the pool is private anonymous memory
// and FileOf finds nothing.
#pragma once

#include <array>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace planet::server {

class SendMemory {
 public:
  static constexpr size_t kPage = 4096;
  static constexpr size_t kMaxPooled = size_t{16} << 20;  // larger: a mapping of its own
  static constexpr size_t kRegionBytes = size_t{16} << 20;
  static constexpr size_t kMaxWarmFreeBytes = size_t{64} << 20;

  struct Stats {
    size_t mapped = 0;     // bytes mapped by the pool (regions and own mappings)
    size_t in_use = 0;     // bytes of blocks handed out (block sizes, not requested sizes)
    size_t free_warm = 0;  // free bytes whose pages are kept
    size_t free_cold = 0;  // free bytes whose pages were given back
    size_t touched = 0;    // bytes of regions pre-touched (Reserve, KeepReady); never decreases
  };

  enum class Backing { kSharedFile, kAnonymous };
  // Where a block's bytes are in the pool's file: for sendfile(2).
  struct FileRange {
    int fd = -1;
    uint64_t offset = 0;
  };

  explicit SendMemory(Backing backing = Backing::kSharedFile);
  ~SendMemory();  // stops the KeepReady thread and unmaps everything: no block may be in use
  SendMemory(const SendMemory&) = delete;
  SendMemory& operator=(const SendMemory&) = delete;

  // The pool tile bodies use (never destroyed: replies may outlive any server object).
  static SendMemory& Global();

  // The size of the block a request of `size` bytes gets (size > 0).
  static size_t BlockSize(size_t size);

  // A block of at least `size` (> 0) bytes, page-aligned. Throws std::bad_alloc when the system
  // has no memory to map, as operator new does.
  void* Allocate(size_t size);
  // Returns a block: `size` is the size it was allocated with.
  void Free(void* block, size_t size) noexcept;

  // Makes at least `bytes` of memory ready for blocks and has the kernel touch every page of it
  // (reading /dev/zero into it), so blocks carved from it are cheap to send from the start.
  // Costs a few ms per MiB; meant for a background thread at start. Repeated calls add only
  // what is missing; concurrent calls are serialised.
  void Reserve(size_t bytes);

  // From now on keeps at least `bytes` of pre-touched regions ready on a thread of the pool's
  // own: whenever blocks are carved from a ready region, it touches another, as long as the
  // pool has mapped less than `limit` bytes. So the pages a cold tile is written to have been
  // touched even after the start's reserve is used up, and the touching is off the request
  // path. Repeated calls keep the larger of each.
  void KeepReady(size_t bytes, size_t limit);

  Stats stats() const;
  // Whether the pool's memory is the memfd's (kSharedFile and memfd_create worked).
  bool file_backed() const { return file_ >= 0; }

  // The file range holding [p, p + size) when the pool is file backed and the bytes lie within
  // one of its mappings (a block of it); nullopt otherwise (other memory, anonymous pool). The
  // range is valid while the block is allocated.
  std::optional<FileRange> FileOf(const void* p, size_t size) const;

 private:
  static constexpr size_t kClasses = 16 + 4 * 8;  // pages to 64 KiB, then 4 per doubling
  static constexpr size_t kMaxRegionBlock = size_t{1} << 20;  // larger pooled: own mapping
  struct Region {
    char* next = nullptr;
    size_t left = 0;
  };
  static const std::array<size_t, kClasses>& ClassSizes();
  static size_t ClassOf(size_t size);  // size <= kMaxPooled
  struct Mapping {
    size_t size = 0;
    uint64_t offset = 0;  // in file_
  };
  void* Carve(size_t block);  // mutex_ held
  // Fresh memory of `bytes` (whole pages), recorded in mappings_; mutex_ held. Throws
  // std::bad_alloc when the system has none.
  void* Map(size_t bytes);
  // Maps `bytes` of fresh memory: the next stretch of file_, or anonymous memory; nullptr
  // without memory. `offset`: where in file_.
  char* MapFresh(size_t bytes, uint64_t& offset);
  // A new region, touched by the kernel and by this process; nullptr without memory.
  char* MapTouchedRegion(uint64_t& offset);
  // Records a touched region as ready for carving; false (and the region gone) without memory.
  bool AddReadyRegion(char* p, uint64_t offset);  // mutex_ held
  // Gives a block's pages back to the system; the block stays mapped and usable.
  void Release(void* block, size_t bytes) const;
  void Refill();              // the KeepReady thread
  bool RefillWanted() const;  // mutex_ held

  mutable std::mutex mutex_;
  std::array<std::vector<void*>, kClasses> warm_;
  std::array<std::vector<void*>, kClasses> cold_;
  Region current_;
  std::vector<Region> ready_;                // pre-touched regions not yet carved from
  std::map<const char*, Mapping> mappings_;  // by address; mutex_
  Stats stats_;
  int file_ = -1;  // the memfd, or -1: anonymous memory
  std::mutex file_mutex_;
  uint64_t file_end_ = 0;  // file_mutex_
  std::mutex reserving_;
  // KeepReady's thread and what it keeps; guarded by mutex_.
  std::thread refiller_;
  std::condition_variable refill_wanted_;
  size_t keep_ready_ = 0, keep_limit_ = 0;
  bool stopping_ = false;
};

// A standard allocator over SendMemory::Global(), for the byte strings of cached tiles.
template <class T>
struct SendMemoryAllocator {
  using value_type = T;
  SendMemoryAllocator() = default;
  template <class U>
  SendMemoryAllocator(const SendMemoryAllocator<U>&) noexcept {}
  T* allocate(size_t n) { return static_cast<T*>(SendMemory::Global().Allocate(n * sizeof(T))); }
  void deallocate(T* p, size_t n) noexcept { SendMemory::Global().Free(p, n * sizeof(T)); }
  friend bool operator==(const SendMemoryAllocator&, const SendMemoryAllocator&) { return true; }
};

// Bytes that are sent: a std::string whose memory comes from SendMemory.
using SendBytes = std::basic_string<char, std::char_traits<char>, SendMemoryAllocator<char>>;

}  // namespace planet::server
