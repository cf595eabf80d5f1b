// The listener's defences against slow clients, without sockets: timeouts that shrink as the
// connection slots fill, and the order in which waiting connections give up their slot.
#include "connection_slots.h"

#include <gtest/gtest.h>

#include <memory>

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

TEST(WaitingConnections, NewConnectionsGiveUpTheirSlotOldestFirstBeforeKeptAliveOnes) {
  Waiting waiting;
  auto kept = std::make_shared<int>(1), first = std::make_shared<int>(2),
       second = std::make_shared<int>(3);
  Waiting::Membership m_kept, m_first, m_second;
  waiting.Join(m_kept, kept, Waiting::Kind::kKeptAlive);
  waiting.Join(m_first, first, Waiting::Kind::kNew);
  waiting.Join(m_second, second, Waiting::Kind::kNew);
  EXPECT_EQ(waiting.size(), 3u);
  EXPECT_EQ(waiting.TakeOldest(), first);
  EXPECT_EQ(waiting.TakeOldest(), second);
  EXPECT_EQ(waiting.TakeOldest(), kept);
  EXPECT_EQ(waiting.TakeOldest(), nullptr);
  waiting.Leave(m_first);  // taken already: nothing to do
  EXPECT_EQ(waiting.size(), 0u);
}

TEST(WaitingConnections, JoiningAgainMovesToTheBackAndLeavingRemoves) {
  Waiting waiting;
  auto a = std::make_shared<int>(1), b = std::make_shared<int>(2), c = std::make_shared<int>(3);
  Waiting::Membership ma, mb, mc;
  waiting.Join(ma, a, Waiting::Kind::kNew);
  waiting.Join(mb, b, Waiting::Kind::kNew);
  waiting.Join(mc, c, Waiting::Kind::kNew);
  waiting.Join(ma, a, Waiting::Kind::kKeptAlive);  // a request answered, waiting again
  waiting.Leave(mb);                               // a request arrived
  EXPECT_EQ(waiting.size(), 2u);
  EXPECT_EQ(waiting.TakeOldest(), c);
  EXPECT_EQ(waiting.TakeOldest(), a);
}

TEST(WaitingConnections, ConnectionsBeingDestroyedAreSkipped) {
  Waiting waiting;
  auto gone = std::make_shared<int>(1), live = std::make_shared<int>(2);
  Waiting::Membership m_gone, m_live;
  waiting.Join(m_gone, gone, Waiting::Kind::kNew);
  waiting.Join(m_live, live, Waiting::Kind::kNew);
  gone.reset();  // its destructor has not left the line yet
  EXPECT_EQ(waiting.TakeOldest(), live);
  waiting.Leave(m_gone);
  EXPECT_EQ(waiting.size(), 0u);
}

}  // namespace
}  // namespace planet::server
