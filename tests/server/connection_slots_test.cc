// The listener's defences against slow clients, without a server: timeouts that shrink as the
// connection slots fill, the order in which waiting connections give up their slot, and the test
// of whether a waiting connection's request has arrived (on a socket pair).
#include "connection_slots.h"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <memory>
#include <random>
#include <string>
#include <vector>

namespace planet::server {
namespace {

using std::chrono::milliseconds;

TEST(TimeoutUnderPressure, IsTheConfiguredTimeoutUpToHalfTheSlots) {
  for (size_t used : {0, 1, 500, 512}) {
    EXPECT_EQ(TimeoutUnderPressure(milliseconds(10000), used, 1024), milliseconds(10000)) << used;
  }
}

TEST(TimeoutUnderPressure, ShrinksSteadilyToATenthAtTheLimit) {
  milliseconds previous = milliseconds(10000);
  for (size_t used = 513; used <= 1024; ++used) {
    const milliseconds t = TimeoutUnderPressure(milliseconds(10000), used, 1024);
    EXPECT_LE(t, previous) << used;
    previous = t;
  }
  EXPECT_EQ(TimeoutUnderPressure(milliseconds(10000), 768, 1024), milliseconds(5500));
  EXPECT_EQ(TimeoutUnderPressure(milliseconds(10000), 1024, 1024), milliseconds(1000));
  EXPECT_EQ(TimeoutUnderPressure(milliseconds(10000), 5000, 1024), milliseconds(1000));
}

TEST(TimeoutUnderPressure, NeverGoesBelowTheFloorOrAboveTheConfiguredTimeout) {
  EXPECT_EQ(TimeoutUnderPressure(milliseconds(2000), 1024, 1024), kPressureMinTimeout);
  EXPECT_EQ(TimeoutUnderPressure(milliseconds(300), 1024, 1024), milliseconds(300));
  EXPECT_EQ(TimeoutUnderPressure(milliseconds(300), 0, 0), milliseconds(300));
}

using Waiting = WaitingConnections<int>;
constexpr Waiting::Kind kNew = Waiting::Kind::kNew;
constexpr Waiting::Kind kKeptAlive = Waiting::Kind::kKeptAlive;

// A moment `ms` milliseconds into a test (the lines keep whatever clock they are given).
Waiting::Clock::time_point At(int ms) { return Waiting::Clock::time_point(milliseconds(ms)); }

// A session of these tests: something shared, and its place in the lines.
struct Session {
  std::shared_ptr<int> self = std::make_shared<int>(0);
  Waiting::Membership membership;
};

class WaitingConnectionsTest : public ::testing::Test {
 protected:
  void Join(Session& s, Waiting::Kind kind, int ms) {
    waiting.Join(s.membership, s.self, kind, At(ms));
  }
  Waiting waiting;
  Session a, b, c;
};

TEST_F(WaitingConnectionsTest, NewConnectionsGiveUpTheirSlotOldestFirstBeforeKeptAliveOnes) {
  Join(c, kKeptAlive, 0);
  Join(a, kNew, 1);
  Join(b, kNew, 2);
  EXPECT_EQ(waiting.size(), 3u);
  EXPECT_EQ(waiting.TakeOldest(), a.self);
  EXPECT_EQ(waiting.TakeOldest(), b.self);
  EXPECT_EQ(waiting.TakeOldest(), c.self);
  EXPECT_EQ(waiting.TakeOldest(), nullptr);
  waiting.Leave(a.membership);  // taken already: nothing to do
  EXPECT_EQ(waiting.size(), 0u);
}

TEST_F(WaitingConnectionsTest, JoiningTheOtherLineMovesToItsBackAndLeavingRemoves) {
  Join(a, kNew, 0);
  Join(b, kNew, 1);
  Join(c, kNew, 2);
  Join(a, kKeptAlive, 3);       // a request answered, waiting again
  waiting.Leave(b.membership);  // a request arrived
  EXPECT_EQ(waiting.size(), 2u);
  EXPECT_EQ(waiting.TakeOldest(), c.self);
  EXPECT_EQ(waiting.TakeOldest(), a.self);
}

TEST_F(WaitingConnectionsTest, JoiningTheSameLineAgainKeepsTheAgeOfTheWait) {
  Join(a, kNew, 0);  // accepted
  Join(b, kNew, 1);
  Join(a, kNew, 2);  // its first read starts: still the same wait
  EXPECT_EQ(waiting.size(), 2u);
  EXPECT_EQ(waiting.NextSince(), At(0));
  EXPECT_EQ(waiting.TakeOldest(), a.self);
  EXPECT_EQ(waiting.TakeOldest(), b.self);
}

TEST_F(WaitingConnectionsTest, ATakenConnectionStaysOutOfLineUntilItKeepsItsSlot) {
  Join(a, kNew, 0);
  Join(b, kNew, 1);
  EXPECT_EQ(waiting.TakeOldest(), a.self);
  Join(a, kNew, 2);  // its read started before it was asked
  EXPECT_EQ(waiting.size(), 1u);
  waiting.Keep(a.membership);  // its request had arrived
  EXPECT_EQ(waiting.size(), 1u);
  Join(a, kKeptAlive, 3);  // answered, waiting again
  EXPECT_EQ(waiting.TakeOldest(), b.self);
  EXPECT_EQ(waiting.TakeOldest(), a.self);
  EXPECT_EQ(waiting.TakeOldest(), nullptr);
}

TEST_F(WaitingConnectionsTest, OnlyTheOldestThatHasWaitedLongEnoughIsTaken) {
  Join(a, kNew, 10);
  Join(b, kNew, 50);
  EXPECT_EQ(waiting.TakeOldest(At(5)), nullptr);
  EXPECT_EQ(waiting.TakeOldest(At(20)), a.self);
  EXPECT_EQ(waiting.TakeOldest(At(49)), nullptr);
  EXPECT_EQ(waiting.size(), 1u);
  EXPECT_EQ(waiting.TakeOldest(At(50)), b.self);
}

TEST_F(WaitingConnectionsTest, AKeptAliveConnectionIsTakenOnlyWhenNoNewOneWaitsHoweverLong) {
  Join(c, kKeptAlive, 0);
  Join(a, kNew, 40);
  EXPECT_EQ(waiting.NextSince(), At(40));
  EXPECT_EQ(waiting.TakeOldest(At(30)), nullptr);  // the new one is too new; the kept one waits
  EXPECT_EQ(waiting.TakeOldest(At(40)), a.self);
  EXPECT_EQ(waiting.NextSince(), At(0));
  EXPECT_EQ(waiting.TakeOldest(At(30)), c.self);
}

TEST_F(WaitingConnectionsTest, NextSinceIsTheWaitOfTheOneToBeTakenNext) {
  EXPECT_EQ(waiting.NextSince(), std::nullopt);
  Join(a, kNew, 30);
  Join(b, kNew, 35);
  EXPECT_EQ(waiting.NextSince(), At(30));
  waiting.Leave(a.membership);
  EXPECT_EQ(waiting.NextSince(), At(35));
  EXPECT_EQ(waiting.TakeOldest(), b.self);
  EXPECT_EQ(waiting.NextSince(), std::nullopt);
}

TEST_F(WaitingConnectionsTest, ATakenConnectionCountsUntilItKeepsItsSlotOrEnds) {
  Join(a, kNew, 0);
  Join(b, kNew, 1);
  EXPECT_EQ(waiting.taken(), 0u);
  waiting.TakeOldest();
  waiting.TakeOldest();
  EXPECT_EQ(waiting.taken(), 2u);
  Join(c, kKeptAlive, 2);
  waiting.Keep(a.membership);  // its request had arrived
  waiting.Keep(a.membership);  // once only
  EXPECT_EQ(waiting.taken(), 1u);
  waiting.Leave(b.membership);  // closing: still on its way out
  EXPECT_EQ(waiting.taken(), 1u);
  waiting.End(b.membership);  // destroyed
  EXPECT_EQ(waiting.taken(), 0u);
  waiting.End(c.membership);  // never taken: out of line, and nothing to count
  EXPECT_EQ(waiting.size(), 0u);
  EXPECT_EQ(waiting.taken(), 0u);
}

TEST_F(WaitingConnectionsTest, ConnectionsBeingDestroyedAreSkipped) {
  Join(a, kNew, 0);
  Join(b, kNew, 1);
  a.self.reset();  // its destructor has not left the line yet
  EXPECT_EQ(waiting.TakeOldest(), b.self);
  EXPECT_EQ(waiting.taken(), 1u);  // the live one only
  waiting.End(a.membership);
  EXPECT_EQ(waiting.size(), 0u);
  EXPECT_EQ(waiting.taken(), 1u);
}

// One line per I/O thread (WaitingLines): the listener takes from them what one line would.
using Lines = WaitingLines<int>;

TEST(WaitingLines, ANewConnectionInAnyLineGoesBeforeAnOlderKeptAliveOne) {
  Lines lines(2);
  Session kept, fresh, later;
  lines.line(0).Join(kept.membership, kept.self, kKeptAlive, At(0));
  lines.line(1).Join(later.membership, later.self, kNew, At(5));
  lines.line(0).Join(fresh.membership, fresh.self, kNew, At(2));
  EXPECT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines.NextSince(), At(2));
  EXPECT_EQ(lines.TakeOldest(At(1)), nullptr);  // the oldest new one has not waited long enough
  EXPECT_EQ(lines.TakeOldest(), fresh.self);
  EXPECT_EQ(lines.TakeOldest(), later.self);
  EXPECT_EQ(lines.NextSince(), At(0));
  EXPECT_EQ(lines.taken(), 2u);
  EXPECT_EQ(lines.TakeOldest(), kept.self);
  EXPECT_EQ(lines.TakeOldest(), nullptr);
  EXPECT_EQ(lines.NextSince(), std::nullopt);
  EXPECT_EQ(lines.size(), 0u);
  EXPECT_EQ(lines.taken(), 3u);
  lines.line(1).Keep(later.membership);
  EXPECT_EQ(lines.taken(), 2u);
}

TEST(WaitingLines, TakeInTheOrderOfOneLineFedTheSameJoinsAndLeaves) {
  // A deterministic sequence of joins (either kind, any line) and leaves on 24 sessions, done
  // to one WaitingConnections and to WaitingLines of three; then both are emptied in turn.
  constexpr int kSessions = 24;
  struct Pair {
    std::shared_ptr<int> self;
    Waiting::Membership one, sharded;
    size_t line = 0;
  };
  std::vector<Pair> sessions(kSessions);
  Waiting one;
  Lines lines(3);
  std::mt19937 rng(15);
  for (int i = 0; i < kSessions; ++i) {
    sessions[i].self = std::make_shared<int>(i);
    sessions[i].line = rng() % lines.count();
  }
  for (int ms = 0; ms < 400; ++ms) {
    Pair& s = sessions[rng() % kSessions];
    switch (rng() % 3) {
      case 0:
        one.Leave(s.one);
        lines.line(s.line).Leave(s.sharded);
        break;
      default: {
        const Waiting::Kind kind = rng() % 2 ? kNew : kKeptAlive;
        one.Join(s.one, s.self, kind, At(ms));
        lines.line(s.line).Join(s.sharded, s.self, kind, At(ms));
      }
    }
  }
  ASSERT_EQ(lines.size(), one.size());
  ASSERT_GT(one.size(), 4u);  // the sequence leaves some of each kind waiting
  while (one.size() > 0) {
    EXPECT_EQ(lines.NextSince(), one.NextSince());
    const std::shared_ptr<int> expected = one.TakeOldest();
    EXPECT_EQ(lines.TakeOldest(), expected) << "session " << *expected;
  }
  EXPECT_EQ(lines.TakeOldest(), nullptr);
  EXPECT_EQ(lines.taken(), one.taken());
}

// A connected pair of stream sockets: what the client writes, the server's side receives.
class SocketPair {
 public:
  SocketPair() { EXPECT_EQ(::socketpair(AF_UNIX, SOCK_STREAM, 0, fds_), 0); }
  ~SocketPair() {
    ::close(fds_[0]);
    CloseClient();
  }
  void CloseClient() {
    if (fds_[1] >= 0) ::close(fds_[1]);
    fds_[1] = -1;
  }
  int server() const { return fds_[0]; }
  void Send(std::string_view bytes) {
    ASSERT_EQ(::send(fds_[1], bytes.data(), bytes.size(), 0), static_cast<ssize_t>(bytes.size()));
  }
  // Everything waiting on the server's side, taken.
  std::string Drain() {
    std::string out(1 << 16, '\0');
    const ssize_t n = ::recv(fds_[0], out.data(), out.size(), MSG_DONTWAIT);
    out.resize(n > 0 ? static_cast<size_t>(n) : 0);
    return out;
  }

 private:
  int fds_[2] = {-1, -1};
};

constexpr std::string_view kHead = "GET /healthz HTTP/1.1\r\nHost: a\r\n\r\n";

TEST(RequestHeadArrived, NothingReadAndNothingWaitingIsNotArrived) {
  SocketPair pair;
  EXPECT_FALSE(RequestHeadArrived(pair.server(), "", 16384));
}

TEST(RequestHeadArrived, AWholeHeadWaitingInTheSocketHasArrivedAndStaysThere) {
  SocketPair pair;
  pair.Send(kHead);
  EXPECT_TRUE(RequestHeadArrived(pair.server(), "", 16384));
  EXPECT_EQ(pair.Drain(), kHead);  // looked at, not taken
}

TEST(RequestHeadArrived, AWholeHeadAlreadyReadHasArrived) {
  SocketPair pair;
  EXPECT_TRUE(RequestHeadArrived(pair.server(), kHead, 16384));
}

TEST(RequestHeadArrived, TheBlankLineMaySpanTheBytesReadAndThoseWaiting) {
  for (size_t split = 1; split < kHead.size(); ++split) {
    SocketPair pair;
    pair.Send(kHead.substr(split));
    EXPECT_TRUE(RequestHeadArrived(pair.server(), kHead.substr(0, split), 16384)) << split;
  }
}

TEST(RequestHeadArrived, ASlowClientsHalfHeadHasNotArrivedHoweverItIsSplit) {
  const std::string half = "GET /healthz HTTP/1.1\r\nHost: a\r\nX-Slow: aaaa\r\n";
  for (size_t split = 0; split <= half.size(); ++split) {
    SocketPair pair;
    if (split < half.size()) pair.Send(std::string_view(half).substr(split));
    EXPECT_FALSE(RequestHeadArrived(pair.server(), std::string_view(half).substr(0, split), 16384))
        << split;
  }
}

TEST(RequestHeadArrived, AHeadEndingBeyondTheLimitHasNotArrived) {
  const std::string head = "GET / HTTP/1.1\r\nX-Long: " + std::string(200, 'a') + "\r\n\r\n";
  SocketPair pair;
  pair.Send(head);
  EXPECT_FALSE(RequestHeadArrived(pair.server(), "", 100));
  EXPECT_FALSE(RequestHeadArrived(pair.server(), std::string_view(head).substr(0, 150), 100));
  EXPECT_TRUE(RequestHeadArrived(pair.server(), "", head.size()));
}

TEST(RequestHeadArrived, AnEndedStreamOrABadSocketIsNotArrived) {
  SocketPair pair;
  pair.CloseClient();
  EXPECT_FALSE(RequestHeadArrived(pair.server(), "", 16384));
  EXPECT_FALSE(RequestHeadArrived(-1, "", 16384));
}

}  // namespace
}  // namespace planet::server
