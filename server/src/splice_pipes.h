// Pipes for sending large cached bodies with vmsplice(2) and splice(2) (internal).
//
// sendfile(2) from the send memory's memfd looks every page up in the file's page cache, and for
// a 320 KB body that lookup is a seventh of the server's cycles. vmsplice instead takes the
// pages of the body's mapping (already mapped, so no lookup in the file) into a pipe by
// reference, and splice moves them on to the socket, still by reference: 21–31 % less CPU per
// 320 KB body (bench/server/body_send.cc, docs/benchmarks.md "The hit path"). It pays only with
// a pipe large enough for the body in one call (1 MiB; the default 64 KiB costs more than
// sendfile), so such pipes are kept and reused here rather than made per write.
//
// Pipes are limited: at most kMaxSplicePipes exist at once (the server keeps their descriptors
// out of its connection budget), and an unprivileged user's pipes are limited by the kernel
// (/proc/sys/fs/pipe-user-pages-soft, shared by all processes of the user: containers running
// as one uid on a host share it). Past either, Lease finds none and the writer falls back to
// sendfile: the same bytes, a little more CPU. After the system refuses a pipe, Lease asks for
// no new one for kSplicePipeRetryInterval (free pipes are still reused), so that a server past
// the user's limit spends no system calls per large body on pipes it cannot have.
#pragma once

#include <chrono>
#include <cstddef>
#include <optional>

namespace planet::server {

// Bodies of at least this many bytes go through a pipe (when one can be had): measured cheaper
// than sendfile for fpt 8's 54 KB and glb 8's 320 KB, and for glb 6's whole reply of 23 KB
// (docs/benchmarks.md, "The hit path", "The whole reply by reference").
inline constexpr size_t kSpliceMinBytes = 16 * 1024;
// The capacity asked of each pipe: fs.pipe-max-size's default, which needs no privilege.
inline constexpr size_t kSplicePipeBytes = size_t{1} << 20;
// At most this many pipes exist at once, in use or kept for reuse.
inline constexpr size_t kMaxSplicePipes = 64;
// Free pipes kept for reuse; more are closed when given back.
inline constexpr size_t kMaxFreeSplicePipes = 32;
// How long Lease makes no new pipe after the system refused one.
inline constexpr std::chrono::milliseconds kSplicePipeRetryInterval{1000};

// One pipe, both ends non-blocking, owned: closed when destroyed unless given back with Recycle.
// Thread-safe as a pool; each SplicePipe is used by one writer at a time.
class SplicePipe {
 public:
  // An empty pipe of kSplicePipeBytes: a reused one, or a new one; nullopt when kMaxSplicePipes
  // exist, or the system gives none (out of descriptors, the per-user pipe limit) now or did
  // less than the retry interval ago.
  static std::optional<SplicePipe> Lease();
  // Gives an empty pipe back for reuse (or closes it, when enough are kept).
  // Precondition: nothing is left in it (everything written to it has been spliced out).
  static void Recycle(SplicePipe pipe);
  // Pipes that exist now (leased and kept), and those of them kept for reuse: for tests.
  static size_t open_count();
  static size_t free_count();
  // Sets the retry interval (kSplicePipeRetryInterval by default) and forgets a refusal: for
  // tests.
  static void set_retry_interval(std::chrono::milliseconds interval);

  SplicePipe(SplicePipe&& other) noexcept;
  SplicePipe& operator=(SplicePipe&& other) noexcept;
  SplicePipe(const SplicePipe&) = delete;
  SplicePipe& operator=(const SplicePipe&) = delete;
  ~SplicePipe();

  int read_end() const { return read_end_; }
  int write_end() const { return write_end_; }

 private:
  SplicePipe(int read_end, int write_end) : read_end_(read_end), write_end_(write_end) {}
  void Close();

  int read_end_ = -1;
  int write_end_ = -1;
};

}  // namespace planet::server
