// The pool of pipes large bodies are sent through: pipes are 1 MiB, reused, limited in number,
// and a pipe that is not given back is closed.
#include "splice_pipes.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <optional>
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

}  // namespace
}  // namespace planet::server
