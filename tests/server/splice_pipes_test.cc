// The pool of pipes large bodies are sent through: pipes are 1 MiB, reused, limited in number,
// and a pipe that is not given back is closed.
#include "splice_pipes.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <thread>
#include <vector>

namespace planet::server {
namespace {

bool IsOpenPipe(int fd) {
  struct stat st {};
  return ::fstat(fd, &st) == 0 && S_ISFIFO(st.st_mode);
}

TEST(SplicePipe, ALeasedPipeHoldsAMebibyteAndDoesNotBlock) {
  std::optional<SplicePipe> pipe = SplicePipe::Lease();
  ASSERT_TRUE(pipe.has_value());
  EXPECT_GE(::fcntl(pipe->write_end(), F_GETPIPE_SZ), static_cast<int>(kSplicePipeBytes));
  EXPECT_TRUE(::fcntl(pipe->read_end(), F_GETFL) & O_NONBLOCK);
  EXPECT_TRUE(::fcntl(pipe->write_end(), F_GETFL) & O_NONBLOCK);
  EXPECT_TRUE(::fcntl(pipe->read_end(), F_GETFD) & FD_CLOEXEC);
  SplicePipe::Recycle(std::move(*pipe));
}

TEST(SplicePipe, ARecycledPipeIsLeasedAgain) {
  std::optional<SplicePipe> first = SplicePipe::Lease();
  ASSERT_TRUE(first.has_value());
  const int read_end = first->read_end();
  SplicePipe::Recycle(std::move(*first));
  const size_t open = SplicePipe::open_count();
  std::optional<SplicePipe> second = SplicePipe::Lease();
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(second->read_end(), read_end);  // the last one given back
  EXPECT_EQ(SplicePipe::open_count(), open);
  SplicePipe::Recycle(std::move(*second));
}

TEST(SplicePipe, APipeNotGivenBackIsClosed) {
  const size_t open = SplicePipe::open_count();
  const size_t free = SplicePipe::free_count();
  int read_end = -1, write_end = -1;
  {
    std::optional<SplicePipe> pipe = SplicePipe::Lease();
    ASSERT_TRUE(pipe.has_value());
    read_end = pipe->read_end(), write_end = pipe->write_end();
    EXPECT_TRUE(IsOpenPipe(read_end));
  }
  // A kept pipe was taken and closed, or a new one was made and closed.
  EXPECT_EQ(SplicePipe::open_count(), free > 0 ? open - 1 : open);
  EXPECT_FALSE(IsOpenPipe(read_end) && IsOpenPipe(write_end));
}

TEST(SplicePipe, NoMoreThanTheLimitExistAndAtMostSomeAreKept) {
  std::vector<SplicePipe> held;
  while (std::optional<SplicePipe> pipe = SplicePipe::Lease()) held.push_back(std::move(*pipe));
  EXPECT_EQ(held.size(), kMaxSplicePipes);  // this process has no other leases now
  EXPECT_EQ(SplicePipe::open_count(), kMaxSplicePipes);
  EXPECT_FALSE(SplicePipe::Lease().has_value());
  for (SplicePipe& pipe : held) SplicePipe::Recycle(std::move(pipe));
  held.clear();
  EXPECT_EQ(SplicePipe::free_count(), kMaxFreeSplicePipes);
  EXPECT_EQ(SplicePipe::open_count(), kMaxFreeSplicePipes);
}

TEST(SplicePipe, AThreadLeasesThePipeItGaveBackLastAndNoOtherThreadDoes) {
  std::optional<SplicePipe> mine = SplicePipe::Lease();
  ASSERT_TRUE(mine.has_value());
  const int read_end = mine->read_end();
  SplicePipe::Recycle(std::move(*mine));
  int other_read_end = -1;
  std::thread other([&other_read_end] {
    std::optional<SplicePipe> pipe = SplicePipe::Lease();
    if (pipe) other_read_end = pipe->read_end();
  });  // its pipe is closed, not given back
  other.join();
  EXPECT_NE(other_read_end, -1);
  EXPECT_NE(other_read_end, read_end);
  std::optional<SplicePipe> again = SplicePipe::Lease();
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->read_end(), read_end);
  SplicePipe::Recycle(std::move(*again));
}

TEST(SplicePipe, ThePipeAThreadKeptIsClosedWhenTheThreadEnds) {
  const size_t open = SplicePipe::open_count();
  int read_end = -1;
  size_t open_while_kept = 0, free_while_kept = 0;
  std::thread thread([&] {
    std::optional<SplicePipe> pipe = SplicePipe::Lease();
    if (!pipe) return;
    read_end = pipe->read_end();
    SplicePipe::Recycle(std::move(*pipe));
    open_while_kept = SplicePipe::open_count();
    free_while_kept = SplicePipe::free_count();
  });
  thread.join();
  ASSERT_NE(read_end, -1);
  EXPECT_GE(free_while_kept, 1u);  // a pipe a thread keeps counts as free
  // It was one kept in the pool, or a new one.
  EXPECT_TRUE(open_while_kept == open || open_while_kept == open + 1) << open_while_kept;
  EXPECT_EQ(SplicePipe::open_count(), open_while_kept - 1);
  EXPECT_FALSE(IsOpenPipe(read_end));
}

TEST(SplicePipe, MovingAPipeMovesItsEnds) {
  std::optional<SplicePipe> pipe = SplicePipe::Lease();
  ASSERT_TRUE(pipe.has_value());
  const int read_end = pipe->read_end();
  SplicePipe moved = std::move(*pipe);
  EXPECT_EQ(moved.read_end(), read_end);
  EXPECT_EQ(pipe->read_end(), -1);
  const size_t open = SplicePipe::open_count();
  pipe.reset();  // the moved-from pipe closes nothing
  EXPECT_EQ(SplicePipe::open_count(), open);
  EXPECT_TRUE(IsOpenPipe(read_end));
  SplicePipe::Recycle(std::move(moved));
}

// While alive, no new descriptor can be opened (the soft RLIMIT_NOFILE is at the lowest free
// one): pipe2 fails with EMFILE, as a server out of descriptors sees it.
class NoNewDescriptors {
 public:
  NoNewDescriptors() {
    ::getrlimit(RLIMIT_NOFILE, &saved_);
    const int lowest_free = ::dup(0);
    ::close(lowest_free);
    rlimit lowered = saved_;
    lowered.rlim_cur = static_cast<rlim_t>(lowest_free);
    ::setrlimit(RLIMIT_NOFILE, &lowered);
  }
  ~NoNewDescriptors() { ::setrlimit(RLIMIT_NOFILE, &saved_); }

 private:
  rlimit saved_{};
};

// Every kept pipe is taken out of the pool first, so that a Lease has to make one; they go back,
// and the default retry interval is restored, whatever the test's outcome.
class SplicePipeRefusal : public ::testing::Test {
 protected:
  void SetUp() override {
    while (SplicePipe::free_count() > 0) held_.push_back(std::move(*SplicePipe::Lease()));
  }
  void TearDown() override {
    for (SplicePipe& pipe : held_) SplicePipe::Recycle(std::move(pipe));
    SplicePipe::set_retry_interval(kSplicePipeRetryInterval);
  }
  // Has the system refuse one pipe: the refusal starts the retry interval.
  static void RefuseOne() {
    NoNewDescriptors limit;
    EXPECT_FALSE(SplicePipe::Lease().has_value());
  }
  void Hold(std::optional<SplicePipe> pipe) {
    if (pipe) held_.push_back(std::move(*pipe));
  }

 private:
  std::vector<SplicePipe> held_;
};

TEST_F(SplicePipeRefusal, AfterTheSystemRefusesAPipeNoneIsAskedForUntilTheRetryInterval) {
  SplicePipe::set_retry_interval(std::chrono::minutes(10));
  const size_t open = SplicePipe::open_count();
  RefuseOne();
  EXPECT_EQ(SplicePipe::open_count(), open);
  // The system would give a pipe now, but none is asked for within the interval.
  EXPECT_FALSE(SplicePipe::Lease().has_value());
  EXPECT_EQ(SplicePipe::open_count(), open);
  SplicePipe::set_retry_interval(std::chrono::milliseconds(0));  // forgets the refusal
  std::optional<SplicePipe> pipe = SplicePipe::Lease();
  EXPECT_TRUE(pipe.has_value());
  Hold(std::move(pipe));
}

TEST_F(SplicePipeRefusal, KeptPipesAreStillLeasedAfterARefusal) {
  SplicePipe::set_retry_interval(std::chrono::minutes(10));
  std::optional<SplicePipe> spare = SplicePipe::Lease();  // made now: none is kept
  ASSERT_TRUE(spare.has_value());
  const int spare_read_end = spare->read_end();
  RefuseOne();
  SplicePipe::Recycle(std::move(*spare));
  std::optional<SplicePipe> again = SplicePipe::Lease();
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->read_end(), spare_read_end);
  Hold(std::move(again));
}

TEST_F(SplicePipeRefusal, ARefusalIsForgottenAfterTheRetryInterval) {
  SplicePipe::set_retry_interval(std::chrono::milliseconds(50));
  RefuseOne();
  ::usleep(100 * 1000);  // past the interval
  std::optional<SplicePipe> pipe = SplicePipe::Lease();
  EXPECT_TRUE(pipe.has_value());
  Hold(std::move(pipe));
}

}  // namespace
}  // namespace planet::server
