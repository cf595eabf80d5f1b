// How the listener keeps slow clients from holding every connection slot (internal): the
// connections waiting on their client for a request, oldest first, in two classes — those that
// have not had a request answered yet (new, slow or silent clients, from their accept) and
// kept-alive ones between requests. At max_connections a new connection takes the slot of the
// oldest waiting one of the first class, else of the second (nginx's reuse of idle connections),
// and the timeouts for a client's request shrink as the slots fill (as Envoy's overload manager
// scales its timeouts).
//
// Under a flood of reconnecting slow clients every accept takes a slot, so without a floor a slot
// would turn over in (slots / accepts per second): milliseconds with few slots, less than a
// loaded server may take to get to a new connection's first read. So a connection gives up its
// slot only after it has waited kReclaimGrace; and the one taken is asked, on its own strand,
// whether its request has arrived — read, or still in the socket (RequestHeadArrived). One whose
// request has arrived keeps its slot, and the next accept asks one more for its own. A slow
// client's request never arrives whole: that is what makes it one.
#pragma once

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <string_view>
#include <vector>

namespace planet::server {

// A connection gives up its slot only after it has waited this long: its client's request
// follows the handshake that made it, so this is a fair chance for the request to arrive, and it
// bounds how fast a flood can turn the slots over. At the limit, with none waiting so long, the
// listener stops accepting until one has or a slot frees (as nginx and HAProxy do at theirs):
// new clients wait in the listen backlog meanwhile, not refused.
inline constexpr std::chrono::milliseconds kReclaimGrace{100};

// Below this share of max_connections in use, timeouts are as configured.
inline constexpr double kPressureStart = 0.5;
// At the limit they are this share of the configured ones...
inline constexpr double kPressureTimeoutShare = 0.1;
// ...but never shorter than this.
inline constexpr std::chrono::milliseconds kPressureMinTimeout{500};

// The timeout for a client's next request when `connections` of `max_connections` slots are in
// use: `base` up to kPressureStart of them, then linearly down to kPressureTimeoutShare of it at
// the limit (and beyond), at least kPressureMinTimeout (or `base`, if shorter).
inline std::chrono::milliseconds TimeoutUnderPressure(std::chrono::milliseconds base,
                                                      size_t connections, size_t max_connections) {
  if (max_connections == 0) return base;
  const double used = static_cast<double>(connections) / static_cast<double>(max_connections);
  if (used <= kPressureStart) return base;
  const double t = std::min(1.0, (used - kPressureStart) / (1.0 - kPressureStart));
  const double share = 1.0 - t * (1.0 - kPressureTimeoutShare);
  const auto scaled =
      std::chrono::milliseconds(std::llround(static_cast<double>(base.count()) * share));
  return std::max(scaled, std::min(base, kPressureMinTimeout));
}

// Whether the head of a connection's next request has arrived whole (up to its blank line): in
// `buffered`, the bytes read and not yet parsed, followed by what waits in `socket`'s receive
// queue, looked at without taking it (MSG_PEEK). At most `max_head_bytes` are looked at: a head
// that does not end within them is not taken as arrived.
bool RequestHeadArrived(int socket, std::string_view buffered, size_t max_head_bytes);

// The waiting connections (T: the session type), thread-safe. A session holds its Membership and
// must End it before it is destroyed (its destructor may).
template <class T>
class WaitingConnections {
 public:
  using Clock = std::chrono::steady_clock;
  enum class Kind { kNew, kKeptAlive };

  class Membership;
  struct Entry {
    std::weak_ptr<T> session;
    Membership* membership = nullptr;
    Clock::time_point since;  // when it began to wait in this line
  };
  class Membership {
    friend class WaitingConnections;
    bool in = false;
    bool taken = false;  // by TakeOldest, until Kept: the session is being asked for its slot
    Kind kind = Kind::kNew;
    typename std::list<Entry>::iterator it;
    // The list node while out of line, kept for the next Join (no allocation per request).
    std::list<Entry> spare;
  };

  // Puts `session` at the back of its kind's line, waiting since `now`: moving it there from the
  // other line; keeping its place if it is in this one already (its wait goes on); not at all
  // while it is taken.
  void Join(Membership& membership, const std::weak_ptr<T>& session, Kind kind,
            Clock::time_point now) {
    std::lock_guard lock(mutex_);
    if (membership.taken || (membership.in && membership.kind == kind)) return;
    auto& line = Line(kind);
    if (membership.in) {
      line.splice(line.end(), Line(membership.kind), membership.it);
    } else if (!membership.spare.empty()) {
      line.splice(line.end(), membership.spare, membership.spare.begin());
    } else {
      line.emplace_back();
    }
    membership.it = std::prev(line.end());
    *membership.it = Entry{session, &membership, now};
    membership.in = true;
    membership.kind = kind;
  }
  // Takes the session out of its line, if it is in one.
  void Leave(Membership& membership) {
    std::lock_guard lock(mutex_);
    LeaveLocked(membership);
  }
  // The session is being destroyed: out of its line, and no longer counted as taken.
  void End(Membership& membership) {
    std::lock_guard lock(mutex_);
    LeaveLocked(membership);
    KeepLocked(membership);
  }
  // Takes out of its line the oldest session of the first kind that has one waiting (kNew before
  // kKeptAlive: a kept-alive connection gives up its slot only when no new one waits), if it has
  // waited since `waited_since` or earlier; else null (also when none waits, or all that do are
  // being destroyed). It stays out (Join does nothing) while it is asked: it gives up its slot,
  // or keeps it (Keep).
  std::shared_ptr<T> TakeOldest(Clock::time_point waited_since = Clock::time_point::max()) {
    std::lock_guard lock(mutex_);
    for (auto* line : {&new_, &kept_alive_}) {
      while (!line->empty()) {
        const Entry entry = line->front();
        if (entry.since > waited_since && !entry.session.expired()) return nullptr;
        entry.membership->in = false;
        entry.membership->spare.splice(entry.membership->spare.end(), *line, line->begin());
        // One being destroyed is passed over: its slot is on its way back anyway.
        if (auto session = entry.session.lock()) {
          entry.membership->taken = true;
          ++taken_;
          return session;
        }
      }
    }
    return nullptr;
  }
  // A session taken keeps its slot: it may Join again (when it next waits on its client).
  void Keep(Membership& membership) {
    std::lock_guard lock(mutex_);
    KeepLocked(membership);
  }
  // Sessions taken that have neither kept their slot nor ended: slots already on their way back.
  size_t taken() const {
    std::lock_guard lock(mutex_);
    return taken_;
  }
  // The line of the session TakeOldest would take next, and since when it has waited; nothing
  // if none waits.
  struct Next {
    Kind kind;
    Clock::time_point since;
  };
  std::optional<Next> Peek() const {
    std::lock_guard lock(mutex_);
    if (!new_.empty()) return Next{Kind::kNew, new_.front().since};
    if (!kept_alive_.empty()) return Next{Kind::kKeptAlive, kept_alive_.front().since};
    return std::nullopt;
  }
  // Since when the session TakeOldest would take next has waited; nothing if none waits.
  std::optional<Clock::time_point> NextSince() const {
    const std::optional<Next> next = Peek();
    if (!next) return std::nullopt;
    return next->since;
  }
  size_t size() const {
    std::lock_guard lock(mutex_);
    return new_.size() + kept_alive_.size();
  }

 private:
  using Entries = std::list<Entry>;
  Entries& Line(Kind kind) { return kind == Kind::kNew ? new_ : kept_alive_; }
  void LeaveLocked(Membership& membership) {
    if (!membership.in) return;
    membership.spare.splice(membership.spare.end(), Line(membership.kind), membership.it);
    membership.in = false;
  }
  void KeepLocked(Membership& membership) {
    if (!membership.taken) return;
    membership.taken = false;
    --taken_;
  }

  mutable std::mutex mutex_;
  Entries new_;
  Entries kept_alive_;
  size_t taken_ = 0;
};

// The waiting connections of every I/O thread, a WaitingConnections each, thread-safe: a
// connection joins and leaves its own thread's line, so the threads never contend for one lock
// between requests (sharing one, two I/O threads made 10,000-21,000 futex calls a second and
// woke each other ~135 times: docs/benchmarks.md, "One waiting line per I/O thread"). Only the
// listener looks across the lines, and what it takes is what one line of all of them would give.
// A connection stays in one line for its life.
template <class T>
class WaitingLines {
 public:
  using Clock = std::chrono::steady_clock;

  explicit WaitingLines(size_t count) {
    assert(count > 0);
    for (size_t i = 0; i < count; ++i) lines_.push_back(std::make_unique<WaitingConnections<T>>());
  }

  size_t count() const { return lines_.size(); }
  WaitingConnections<T>& line(size_t index) {
    assert(index < lines_.size());
    return *lines_[index];
  }

  // As WaitingConnections's, over every line: the oldest session of the first kind any line has
  // waiting (kNew before kKeptAlive), if it has waited since `waited_since`; else null.
  std::shared_ptr<T> TakeOldest(Clock::time_point waited_since = Clock::time_point::max()) {
    // A line's thread may change it between the look and the take (its front left, or was being
    // destroyed and is passed over): then look again, a few times.
    for (size_t tries = 0; tries < 2 * lines_.size() + 2; ++tries) {
      const std::optional<LineNext> best = LineOfNext();
      if (!best) return nullptr;
      if (auto session = lines_[best->line]->TakeOldest(waited_since)) return session;
    }
    return nullptr;
  }
  std::optional<Clock::time_point> NextSince() const {
    const std::optional<LineNext> best = LineOfNext();
    if (!best) return std::nullopt;
    return best->next.since;
  }
  size_t taken() const {
    size_t total = 0;
    for (const auto& line : lines_) total += line->taken();
    return total;
  }
  size_t size() const {
    size_t total = 0;
    for (const auto& line : lines_) total += line->size();
    return total;
  }

 private:
  using Next = typename WaitingConnections<T>::Next;
  struct LineNext {
    size_t line;
    Next next;
  };
  // The line whose next session TakeOldest takes, and that session's wait: one of kNew before
  // one of kKeptAlive, then the one that has waited longest.
  std::optional<LineNext> LineOfNext() const {
    constexpr auto kNew = WaitingConnections<T>::Kind::kNew;
    std::optional<LineNext> best;
    for (size_t i = 0; i < lines_.size(); ++i) {
      const std::optional<Next> next = lines_[i]->Peek();
      if (!next) continue;
      const bool first_kind = next->kind == kNew;
      const bool best_first_kind = best && best->next.kind == kNew;
      if (!best || (first_kind && !best_first_kind) ||
          (first_kind == best_first_kind && next->since < best->next.since)) {
        best = LineNext{i, *next};
      }
    }
    return best;
  }

  std::vector<std::unique_ptr<WaitingConnections<T>>> lines_;
};

}  // namespace planet::server
