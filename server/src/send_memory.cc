// Size-class pool of send buffers (send_memory.h says why it exists).
#include "send_memory.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cstring>
#include <new>
#include <system_error>

namespace planet::server {
namespace {

size_t RoundUpToPages(size_t size) {
  return (size + SendMemory::kPage - 1) / SendMemory::kPage * SendMemory::kPage;
}

// Has the kernel write every page of [p, p + size): reads /dev/zero into it.
void TouchFromKernel(char* p, size_t size) {
  const int zero = open("/dev/zero", O_RDONLY | O_CLOEXEC);
  if (zero < 0) return;  // only slower sends
  for (size_t done = 0; done < size;) {
    const ssize_t n = read(zero, p + done, std::min<size_t>(size - done, size_t{1} << 20));
    if (n <= 0) break;
    done += static_cast<size_t>(n);
  }
  close(zero);
}

}  // namespace

SendMemory& SendMemory::Global() {
  static SendMemory* const pool = new SendMemory();  // never destroyed, on purpose
  return *pool;
}

SendMemory::SendMemory(Backing backing) {
  if (backing == Backing::kSharedFile) {
    file_ = memfd_create("planet-send-memory", MFD_CLOEXEC);  // -1: anonymous memory after all
  }
}

SendMemory::~SendMemory() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  refill_wanted_.notify_all();
  if (refiller_.joinable()) refiller_.join();
  assert(stats_.in_use == 0);
  for (const auto& [p, mapping] : mappings_) munmap(const_cast<char*>(p), mapping.size);
  if (file_ >= 0) close(file_);
}

const std::array<size_t, SendMemory::kClasses>& SendMemory::ClassSizes() {
  static const std::array<size_t, kClasses> sizes = [] {
    std::array<size_t, kClasses> s{};
    for (size_t i = 0; i < 16; ++i) s[i] = (i + 1) * kPage;  // 4 KiB .. 64 KiB
    size_t base = size_t{64} << 10;
    for (size_t d = 0; d < 8; ++d, base *= 2) {
      for (size_t j = 1; j <= 4; ++j) s[16 + 4 * d + j - 1] = base + base / 4 * j;
    }
    return s;
  }();
  return sizes;
}

size_t SendMemory::ClassOf(size_t size) {
  const auto& sizes = ClassSizes();
  return static_cast<size_t>(std::lower_bound(sizes.begin(), sizes.end(), size) - sizes.begin());
}

size_t SendMemory::BlockSize(size_t size) {
  assert(size > 0);
  if (size > kMaxPooled) return RoundUpToPages(size);
  return ClassSizes()[ClassOf(size)];
}

char* SendMemory::MapFresh(size_t bytes, uint64_t& offset) {
  offset = 0;
  if (file_ < 0) {
    void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    return p == MAP_FAILED ? nullptr : static_cast<char*>(p);
  }
  // The file only grows: a stretch of it is never mapped twice, and freed stretches are holes.
  std::lock_guard lock(file_mutex_);
  if (ftruncate(file_, static_cast<off_t>(file_end_ + bytes)) != 0) return nullptr;
  void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, file_,
                 static_cast<off_t>(file_end_));
  if (p == MAP_FAILED) return nullptr;
  offset = file_end_;
  file_end_ += bytes;
  return static_cast<char*>(p);
}

void* SendMemory::Map(size_t bytes) {
  uint64_t offset = 0;
  char* p = MapFresh(bytes, offset);
  if (p == nullptr) throw std::bad_alloc();
  try {
    mappings_.emplace(p, Mapping{bytes, offset});
  } catch (const std::bad_alloc&) {
    munmap(p, bytes);
    throw;
  }
  stats_.mapped += bytes;
  return p;
}

void SendMemory::Release(void* block, size_t bytes) const {
  // Shared file pages: MADV_REMOVE punches them out of the file (a socket holding them keeps
  // its own reference); private pages: dropped, read back as zeros.
  madvise(block, bytes, file_ >= 0 ? MADV_REMOVE : MADV_DONTNEED);
}

std::optional<SendMemory::FileRange> SendMemory::FileOf(const void* p, size_t size) const {
  if (file_ < 0 || p == nullptr) return std::nullopt;
  const char* c = static_cast<const char*>(p);
  std::lock_guard lock(mutex_);
  auto it = mappings_.upper_bound(c);  // the first mapping after p
  if (it == mappings_.begin()) return std::nullopt;
  --it;
  const char* base = it->first;
  if (c + size > base + it->second.size) return std::nullopt;
  return FileRange{file_, it->second.offset + static_cast<uint64_t>(c - base)};
}

void* SendMemory::Carve(size_t block) {
  if (block > kMaxRegionBlock) return Map(block);
  if (current_.left < block) {
    // The rest of the region becomes free blocks of the largest classes that fit.
    while (current_.left >= kPage) {
      const auto& sizes = ClassSizes();
      size_t c = ClassOf(current_.left);
      if (c == kClasses || sizes[c] > current_.left) --c;
      if (stats_.free_warm + sizes[c] <= kMaxWarmFreeBytes) {
        warm_[c].push_back(current_.next);
        stats_.free_warm += sizes[c];
      } else {
        cold_[c].push_back(current_.next);
        stats_.free_cold += sizes[c];
      }
      current_.next += sizes[c];
      current_.left -= sizes[c];
    }
    refill_wanted_.notify_one();  // a ready region is taken, or there is none: make another
    if (!ready_.empty()) {
      current_ = ready_.back();
      ready_.pop_back();
    } else {
      current_ = {static_cast<char*>(Map(kRegionBytes)), kRegionBytes};
    }
  }
  void* p = current_.next;
  current_.next += block;
  current_.left -= block;
  return p;
}

void* SendMemory::Allocate(size_t size) {
  assert(size > 0);
  if (size > kMaxPooled) {
    const size_t bytes = RoundUpToPages(size);
    std::lock_guard lock(mutex_);
    void* p = Map(bytes);
    stats_.in_use += bytes;
    return p;
  }
  const size_t c = ClassOf(size);
  const size_t block = ClassSizes()[c];
  std::lock_guard lock(mutex_);
  void* p = nullptr;
  if (!warm_[c].empty()) {
    p = warm_[c].back();
    warm_[c].pop_back();
    stats_.free_warm -= block;
  } else if (!cold_[c].empty()) {
    p = cold_[c].back();
    cold_[c].pop_back();
    stats_.free_cold -= block;
  } else {
    p = Carve(block);
  }
  stats_.in_use += block;
  return p;
}

void SendMemory::Free(void* block, size_t size) noexcept {
  if (block == nullptr) return;
  if (size > kMaxPooled) {
    const size_t bytes = RoundUpToPages(size);
    {
      std::lock_guard lock(mutex_);  // first: the address is not mapped again before it is erased
      mappings_.erase(static_cast<const char*>(block));
      stats_.mapped -= bytes;
      stats_.in_use -= bytes;
    }
    Release(block, bytes);  // a file's pages outlive their mapping
    munmap(block, bytes);
    return;
  }
  const size_t c = ClassOf(size);
  const size_t bytes = ClassSizes()[c];
  // A file-backed block may have been sent from (sendfile): its pages are never written again.
  if (file_ >= 0) Release(block, bytes);
  std::lock_guard lock(mutex_);
  stats_.in_use -= bytes;
  try {
    if (file_ < 0 && stats_.free_warm + bytes <= kMaxWarmFreeBytes) {
      warm_[c].push_back(block);
      stats_.free_warm += bytes;
    } else {
      if (file_ < 0) Release(block, bytes);  // the pages go back; the block stays ours
      cold_[c].push_back(block);
      stats_.free_cold += bytes;
    }
  } catch (const std::bad_alloc&) {
    // No memory for the free list itself: the block is lost to the pool (still mapped).
  }
}

char* SendMemory::MapTouchedRegion(uint64_t& offset) {
  char* p = MapFresh(kRegionBytes, offset);
  if (p == nullptr) return nullptr;
  // The kernel's touch, then this process's own (a page the kernel has written still costs a
  // fault on the first write from user space).
  TouchFromKernel(static_cast<char*>(p), kRegionBytes);
  std::memset(p, 0, kRegionBytes);
  return p;
}

bool SendMemory::AddReadyRegion(char* p, uint64_t offset) {
  try {
    ready_.reserve(ready_.size() + 1);  // so that the push below cannot throw
    mappings_.emplace(p, Mapping{kRegionBytes, offset});
  } catch (const std::bad_alloc&) {
    Release(p, kRegionBytes);
    munmap(p, kRegionBytes);
    return false;
  }
  ready_.push_back({p, kRegionBytes});
  stats_.mapped += kRegionBytes;
  stats_.touched += kRegionBytes;
  return true;
}

void SendMemory::Reserve(size_t bytes) {
  std::lock_guard serialised(reserving_);
  while (true) {
    {
      std::lock_guard lock(mutex_);
      if (stats_.touched >= bytes) return;
    }
    uint64_t offset = 0;
    char* p = MapTouchedRegion(offset);  // slow: outside the lock
    if (p == nullptr) return;
    std::lock_guard lock(mutex_);
    if (!AddReadyRegion(p, offset)) return;
  }
}

bool SendMemory::RefillWanted() const {
  return ready_.size() * kRegionBytes < keep_ready_ && stats_.mapped + kRegionBytes <= keep_limit_;
}

void SendMemory::KeepReady(size_t bytes, size_t limit) {
  std::lock_guard lock(mutex_);
  keep_ready_ = std::max(keep_ready_, bytes);
  keep_limit_ = std::max(keep_limit_, limit);
  if (!refiller_.joinable() && keep_ready_ > 0) {
    try {
      refiller_ = std::thread([this] { Refill(); });
    } catch (const std::system_error&) {
      return;  // no thread: the pool works without (first sends from new regions cost more)
    }
  }
  refill_wanted_.notify_one();
}

void SendMemory::Refill() {
  std::unique_lock lock(mutex_);
  while (true) {
    refill_wanted_.wait(lock, [this] { return stopping_ || RefillWanted(); });
    if (stopping_) return;
    lock.unlock();
    uint64_t offset = 0;
    char* p = MapTouchedRegion(offset);  // slow: outside the lock
    lock.lock();
    if (p == nullptr || !AddReadyRegion(p, offset)) {
      keep_ready_ = 0;  // out of memory: stop keeping regions ready
    }
  }
}

SendMemory::Stats SendMemory::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

}  // namespace planet::server
