// How the listener keeps slow clients from holding every connection slot (internal): the
// connections waiting on their client for a request, oldest first, in two classes — those that
// have not had a request answered yet (new, slow or silent clients) and kept-alive ones between
// requests. At max_connections a new connection takes the slot of the oldest waiting one of the
// first class, else of the second (nginx's reuse of idle connections), and the timeouts for a
// client's request shrink as the slots fill (as Envoy's overload manager scales its timeouts).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <list>
#include <memory>
#include <mutex>

namespace planet::server {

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

// The waiting connections (T: the session type), thread-safe. A session holds its Membership and
// must Leave before it is destroyed (its destructor may).
template <class T>
class WaitingConnections {
 public:
  enum class Kind { kNew, kKeptAlive };

  class Membership {
    friend class WaitingConnections;
    bool in = false;
    Kind kind = Kind::kNew;
    typename std::list<std::pair<std::weak_ptr<T>, Membership*>>::iterator it;
    // The list node while out of line, kept for the next Join (no allocation per request).
    std::list<std::pair<std::weak_ptr<T>, Membership*>> spare;
  };

  // Puts `session` at the back of its kind's line (moving it there if it was in one).
  void Join(Membership& membership, const std::weak_ptr<T>& session, Kind kind) {
    std::lock_guard lock(mutex_);
    auto& line = Line(kind);
    if (membership.in) {
      line.splice(line.end(), Line(membership.kind), membership.it);
    } else if (!membership.spare.empty()) {
      line.splice(line.end(), membership.spare, membership.spare.begin());
    } else {
      line.emplace_back();
    }
    membership.it = std::prev(line.end());
    membership.it->first = session;
    membership.it->second = &membership;
    membership.in = true;
    membership.kind = kind;
  }
  // Takes the session out of its line, if it is in one.
  void Leave(Membership& membership) {
    std::lock_guard lock(mutex_);
    if (!membership.in) return;
    membership.spare.splice(membership.spare.end(), Line(membership.kind), membership.it);
    membership.in = false;
  }
  // Takes the oldest waiting session of the first kind that has one (kNew before kKeptAlive) out
  // of its line; null if none is waiting (or all are being destroyed).
  std::shared_ptr<T> TakeOldest() {
    std::lock_guard lock(mutex_);
    for (auto* line : {&new_, &kept_alive_}) {
      while (!line->empty()) {
        auto [weak, membership] = line->front();
        membership->in = false;
        line->pop_front();
        if (auto session = weak.lock()) return session;
      }
    }
    return nullptr;
  }
  size_t size() const {
    std::lock_guard lock(mutex_);
    return new_.size() + kept_alive_.size();
  }

 private:
  using Entries = std::list<std::pair<std::weak_ptr<T>, Membership*>>;
  Entries& Line(Kind kind) { return kind == Kind::kNew ? new_ : kept_alive_; }

  mutable std::mutex mutex_;
  Entries new_;
  Entries kept_alive_;
};

}  // namespace planet::server
