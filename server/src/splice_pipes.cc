// The pool of splice_pipes.h: one free list and one count for the process, under a mutex, and
// in front of it the pipe each thread gave back last, for its own next lease. A connection's
// writes are all on its I/O thread, so a large body takes no lock in the steady state (one
// shared lock per body was half of the I/O threads' contention: docs/benchmarks.md, "One waiting
// line per I/O thread").
#include "splice_pipes.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cassert>
#include <chrono>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

namespace planet::server {
namespace {

using Clock = std::chrono::steady_clock;

struct Pool {
  std::mutex mutex;
  std::vector<SplicePipe> free;  // empty pipes for reuse
  size_t open = 0;               // pipes that exist: leased and free
  // After the system refused a pipe, no new one is asked for before this time: without it,
  // every large body would pay a pipe2, an fcntl and two closes for nothing.
  Clock::time_point no_new_pipe_until{};
  Clock::duration retry_interval = kSplicePipeRetryInterval;
  std::atomic<size_t> thread_kept{0};  // pipes kept by threads (ThreadPipe), free as well
};

Pool& ThePool() {
  static auto* pool = new Pool;  // never destroyed: pipes may be given back during exit
  return *pool;
}

// The pipe this thread gave back last, if the pool was not already keeping enough; closed when
// the thread ends.
struct ThreadPipe {
  std::optional<SplicePipe> pipe;
  ~ThreadPipe() {
    if (pipe) ThePool().thread_kept.fetch_sub(1, std::memory_order_relaxed);
  }  // then `pipe` closes, uncounting itself
};
thread_local ThreadPipe this_thread_pipe;

}  // namespace

std::optional<SplicePipe> SplicePipe::Lease() {
  Pool& pool = ThePool();
  if (std::optional<SplicePipe>& kept = this_thread_pipe.pipe) {
    std::optional<SplicePipe> pipe = std::move(kept);
    kept.reset();
    pool.thread_kept.fetch_sub(1, std::memory_order_relaxed);
    return pipe;
  }
  {
    std::lock_guard lock(pool.mutex);
    if (!pool.free.empty()) {
      SplicePipe pipe = std::move(pool.free.back());
      pool.free.pop_back();
      return pipe;
    }
    if (pool.open >= kMaxSplicePipes) return std::nullopt;
    if (Clock::now() < pool.no_new_pipe_until) return std::nullopt;  // a refusal is recent
    ++pool.open;  // counted before it exists, so concurrent leases keep to the limit
  }
  int ends[2];
  if (::pipe2(ends, O_NONBLOCK | O_CLOEXEC) == 0) {
    SplicePipe pipe(ends[0], ends[1]);  // from here on, its destructor uncounts it
    // A smaller pipe would cost more than sendfile (the header's note): none, then.
    const int capacity = ::fcntl(ends[1], F_SETPIPE_SZ, static_cast<int>(kSplicePipeBytes));
    if (capacity >= static_cast<int>(kSplicePipeBytes)) return pipe;
    std::lock_guard lock(pool.mutex);
    pool.no_new_pipe_until = Clock::now() + pool.retry_interval;
    return std::nullopt;  // `pipe` is closed after `lock` is released (Close takes it)
  }
  std::lock_guard lock(pool.mutex);
  --pool.open;
  pool.no_new_pipe_until = Clock::now() + pool.retry_interval;
  return std::nullopt;
}

void SplicePipe::Recycle(SplicePipe pipe) {
  Pool& pool = ThePool();
  if (std::optional<SplicePipe>& kept = this_thread_pipe.pipe) {
    std::swap(*kept, pipe);  // the thread keeps the last one given back; the other goes on
  } else if (pool.thread_kept.load(std::memory_order_relaxed) < kMaxFreeSplicePipes) {
    kept.emplace(std::move(pipe));
    pool.thread_kept.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  std::lock_guard lock(pool.mutex);
  if (pool.free.size() + pool.thread_kept.load(std::memory_order_relaxed) < kMaxFreeSplicePipes) {
    pool.free.push_back(std::move(pipe));
  }
  // else `pipe` is closed: a parameter, it is destroyed after `lock` has been released (its
  // destructor takes the lock).
}

size_t SplicePipe::open_count() {
  Pool& pool = ThePool();
  std::lock_guard lock(pool.mutex);
  return pool.open;
}

size_t SplicePipe::free_count() {
  Pool& pool = ThePool();
  std::lock_guard lock(pool.mutex);
  return pool.free.size() + pool.thread_kept.load(std::memory_order_relaxed);
}

void SplicePipe::set_retry_interval(std::chrono::milliseconds interval) {
  Pool& pool = ThePool();
  std::lock_guard lock(pool.mutex);
  pool.retry_interval = interval;
  pool.no_new_pipe_until = {};
}

SplicePipe::SplicePipe(SplicePipe&& other) noexcept
    : read_end_(std::exchange(other.read_end_, -1)),
      write_end_(std::exchange(other.write_end_, -1)) {}

SplicePipe& SplicePipe::operator=(SplicePipe&& other) noexcept {
  if (this != &other) {
    Close();
    read_end_ = std::exchange(other.read_end_, -1);
    write_end_ = std::exchange(other.write_end_, -1);
  }
  return *this;
}

SplicePipe::~SplicePipe() { Close(); }

void SplicePipe::Close() {
  if (read_end_ < 0) return;
  ::close(read_end_);
  ::close(write_end_);
  read_end_ = write_end_ = -1;
  Pool& pool = ThePool();
  std::lock_guard lock(pool.mutex);
  assert(pool.open > 0);
  --pool.open;
}

}  // namespace planet::server
