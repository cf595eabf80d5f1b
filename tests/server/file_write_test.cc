// WriteHeadAndBody and AsyncWriteHeadAndBody over a real loopback TCP connection: the head and the
// file range arrive whole and in order (also when the socket fills and the write waits, and
// whether a large body goes through a pipe or, with no pipe to be had, by sendfile), cancelling
// the socket abandons a write the client does not read (and closes its pipe), and a client that
// goes away fails the write.
#include "file_write.h"

#include <gtest/gtest.h>

#include <boost/asio.hpp>
#include <chrono>
#include <cstring>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "send_memory.h"
#include "splice_pipes.h"

namespace planet::server {
namespace {

namespace net = boost::asio;
using tcp = net::ip::tcp;

// A connected pair on 127.0.0.1: `server` (written to) and `client` (read from).
struct Connection {
  net::io_context ioc;
  tcp::socket server{ioc}, client{ioc};
  Connection() {
    tcp::acceptor acceptor(ioc, tcp::endpoint(net::ip::make_address("127.0.0.1"), 0));
    client.connect(acceptor.local_endpoint());
    acceptor.accept(server);
  }
};

// A block of `size` bytes of a pattern in `pool`, and its file range.
char* PatternBlock(SendMemory& pool, size_t size, SendMemory::FileRange& file) {
  auto* p = static_cast<char*>(pool.Allocate(size));
  for (size_t i = 0; i < size; ++i) p[i] = static_cast<char>((i * 7 + i / 4096) & 0xff);
  file = *pool.FileOf(p, size);
  return p;
}

// A reply head of two parts (status line, blank line) with two empty ones between.
struct Head {
  std::string status = "HTTP/1.1 200 OK\r\n", end = "\r\n";
  std::array<net::const_buffer, 4> buffers() const {
    return {net::buffer(status), net::const_buffer(), net::const_buffer(), net::buffer(end)};
  }
  std::string text() const { return status + end; }
};

// Runs `c`'s I/O while a client thread reads `total` bytes; returns them.
std::string RunReading(Connection& c, size_t total) {
  std::string received(total, '\0');
  std::thread reader([&] { net::read(c.client, net::buffer(received)); });
  c.ioc.run();
  reader.join();
  return received;
}

TEST(FileWrite, TheHeadThenTheFileRangeArriveWholeAndInOrder) {
  SendMemory pool;
  ASSERT_TRUE(pool.file_backed());
  for (size_t size : {size_t{1}, size_t{20'000}, size_t{12} << 20}) {  // 12 MiB: the socket fills
    SCOPED_TRACE(size);
    Connection c;
    SendMemory::FileRange file;
    char* body = PatternBlock(pool, size + 5, file);
    file.offset += 5;  // a range inside the block
    const std::string a = "HTTP/1.1 200 OK\r\n", b = "", d = "Content-Length: x\r\n", e = "\r\n";
    const std::array<net::const_buffer, 4> head = {net::buffer(a), net::buffer(b), net::buffer(d),
                                                   net::buffer(e)};
    std::optional<boost::system::error_code> result;
    size_t written = 0;
    AsyncWriteHeadAndBody(
        c.server, c.ioc.get_executor(), head, std::string_view(body + 5, size), file,
        [&](boost::system::error_code ec, size_t n) { result = ec, written = n; });
    EXPECT_FALSE(result.has_value());  // never from within the call
    const size_t total = a.size() + d.size() + e.size() + size;
    std::string received(total, '\0');
    std::thread reader([&] { net::read(c.client, net::buffer(received)); });
    c.ioc.run();
    reader.join();
    ASSERT_TRUE(result.has_value());
    EXPECT_FALSE(*result) << result->message();
    EXPECT_EQ(written, total);
    EXPECT_EQ(received, a + d + e + std::string(body + 5, size));
    pool.Free(body, size + 5);
  }
}

// The body is large, so it goes through a pipe; abandoned, the pipe still holds bytes of it and
// is closed, not kept for reuse.
TEST(FileWrite, CancellingTheSocketAbandonsAWriteAndClosesItsPipe) {
  SendMemory pool;
  const size_t free = SplicePipe::free_count();
  const size_t leased = SplicePipe::open_count() - free;
  Connection c;
  const size_t size = size_t{64} << 20;  // far more than the socket buffers hold
  SendMemory::FileRange file;
  char* body = PatternBlock(pool, size, file);
  const std::string a = "head";
  const std::array<net::const_buffer, 4> head = {net::buffer(a), net::const_buffer(),
                                                 net::const_buffer(), net::const_buffer()};
  std::optional<boost::system::error_code> result;
  size_t written = 0;
  AsyncWriteHeadAndBody(c.server, c.ioc.get_executor(), head, std::string_view(body, size), file,
                        [&](boost::system::error_code ec, size_t n) { result = ec, written = n; });
  net::steady_timer timer(c.ioc, std::chrono::milliseconds(200));
  timer.async_wait([&](boost::system::error_code) {
    EXPECT_EQ(SplicePipe::open_count() - SplicePipe::free_count(), leased + 1);  // in use
    c.server.cancel();
  });
  c.ioc.run();
  // The pipe is neither leased nor kept any more: closed.
  EXPECT_EQ(SplicePipe::open_count() - SplicePipe::free_count(), leased);
  EXPECT_EQ(SplicePipe::free_count(), free > 0 ? free - 1 : 0);
  ASSERT_TRUE(result.has_value());
  EXPECT_EQ(*result, net::error::operation_aborted);
  EXPECT_GT(written, a.size());
  EXPECT_LT(written, a.size() + size);
  pool.Free(body, size);
}

// What the socket takes at once is written within the call, from memory or from the file; the
// rest (a body larger than the socket holds) follows, and only then is `done` called.
TEST(FileWrite, WhatTheSocketTakesIsWrittenWithinTheCall) {
  SendMemory pool;
  for (const bool from_file : {false, true}) {
    for (size_t size : {size_t{3000}, size_t{48} << 20}) {
      SCOPED_TRACE(testing::Message() << "file " << from_file << ", size " << size);
      Connection c;
      SendMemory::FileRange file;
      char* body = PatternBlock(pool, size, file);
      const Head head;
      std::optional<boost::system::error_code> result;
      size_t written = 0, done_written = 0;
      boost::system::error_code ec;
      const WriteStart start = WriteHeadAndBody(
          c.server, c.ioc.get_executor(), head.buffers(), std::string_view(body, size),
          from_file ? std::optional(file) : std::nullopt, written, ec,
          [&](boost::system::error_code error, size_t n) { result = error, done_written = n; });
      const size_t total = head.text().size() + size;
      if (size < 4096) {
        ASSERT_EQ(start, WriteStart::kDone);
        EXPECT_EQ(written, total);
      } else {
        ASSERT_EQ(start, WriteStart::kPending);  // 48 MiB: more than the socket holds
        EXPECT_LT(written, total);
      }
      EXPECT_FALSE(ec);
      EXPECT_FALSE(result.has_value());
      const std::string received = RunReading(c, total);
      if (start == WriteStart::kPending) {
        ASSERT_TRUE(result.has_value());
        EXPECT_FALSE(*result) << result->message();
        EXPECT_EQ(done_written, total);
      }
      EXPECT_EQ(received, head.text() + std::string(body, size));
      pool.Free(body, size);
    }
  }
}

// The head and `size` bytes of a pattern from `pool`'s file, written asynchronously to a client
// that reads everything; what arrives must be the head and the body, and `done` says all.
void ExpectWholeReply(SendMemory& pool, size_t size) {
  Connection c;
  SendMemory::FileRange file;
  char* body = PatternBlock(pool, size, file);
  const Head head;
  std::optional<boost::system::error_code> result;
  size_t written = 0;
  AsyncWriteHeadAndBody(c.server, c.ioc.get_executor(), head.buffers(),
                        std::string_view(body, size), file,
                        [&](boost::system::error_code ec, size_t n) { result = ec, written = n; });
  const size_t total = head.text().size() + size;
  const std::string received = RunReading(c, total);
  ASSERT_TRUE(result.has_value());
  EXPECT_FALSE(*result) << result->message();
  EXPECT_EQ(written, total);
  EXPECT_TRUE(received == head.text() + std::string(body, size)) << "the bytes differ";
  pool.Free(body, size);
}

// From kSpliceMinBytes the body goes through a pipe: one that holds all of it (a glb and an fpt of
// depth 8), one that takes several fills (3 MiB, 1 MiB a fill), one the socket cannot take at
// once (48 MiB).
TEST(FileWrite, LargeBodiesGoThroughAPipeThatIsReused) {
  SendMemory pool;
  ASSERT_TRUE(pool.file_backed());
  for (size_t size :
       {kSpliceMinBytes, size_t{54'425}, size_t{319'768}, size_t{3} << 20, size_t{48} << 20}) {
    SCOPED_TRACE(size);
    ExpectWholeReply(pool, size);
    EXPECT_GE(SplicePipe::free_count(), 1u);  // given back, empty, for the next write
    const size_t open = SplicePipe::open_count();
    ExpectWholeReply(pool, size);
    EXPECT_EQ(SplicePipe::open_count(), open);  // the same pipe again
  }
}

// A cached tile's whole reply (CachedTile::reply) is a file range with no head in memory: glb 6's
// 22,792 bytes, through a pipe, arrive alone and whole.
TEST(FileWrite, WithAnEmptyHeadTheFileRangeIsAllThatIsSent) {
  SendMemory pool;
  const size_t size = 22'792;
  ASSERT_GE(size, kSpliceMinBytes);
  Connection c;
  SendMemory::FileRange file;
  char* body = PatternBlock(pool, size, file);
  std::optional<boost::system::error_code> result;
  size_t written = 0;
  AsyncWriteHeadAndBody(c.server, c.ioc.get_executor(), {}, std::string_view(body, size), file,
                        [&](boost::system::error_code ec, size_t n) { result = ec, written = n; });
  const std::string received = RunReading(c, size);
  ASSERT_TRUE(result.has_value());
  EXPECT_FALSE(*result) << result->message();
  EXPECT_EQ(written, size);
  EXPECT_TRUE(received == std::string(body, size)) << "the bytes differ";
  pool.Free(body, size);
}

TEST(FileWrite, WithNoPipeToBeHadALargeBodyGoesBySendfile) {
  SendMemory pool;
  std::vector<SplicePipe> held;
  while (std::optional<SplicePipe> pipe = SplicePipe::Lease()) held.push_back(std::move(*pipe));
  ASSERT_EQ(SplicePipe::free_count(), 0u);
  for (size_t size : {size_t{319'768}, size_t{48} << 20}) {
    SCOPED_TRACE(size);
    ExpectWholeReply(pool, size);
  }
  EXPECT_EQ(SplicePipe::open_count(), held.size());  // none was made
}

// A client that closes without reading fails the write with an error (no SIGPIPE ends the
// process), by sendfile and through a pipe alike.
TEST(FileWrite, AClientThatGoesAwayFailsTheWrite) {
  BlockBrokenPipeSignal();
  SendMemory pool;
  for (size_t size : {size_t{12} << 10, size_t{64} << 20}) {  // below kSpliceMinBytes, above
    SCOPED_TRACE(size);
    Connection c;
    SendMemory::FileRange file;
    char* body = PatternBlock(pool, size, file);
    const std::string a = "head";
    const std::array<net::const_buffer, 4> head = {net::buffer(a), net::const_buffer(),
                                                   net::const_buffer(), net::const_buffer()};
    c.client.set_option(net::socket_base::linger(true, 0));  // closing resets the connection
    c.client.close();
    std::optional<boost::system::error_code> result;
    // The reset may come before or after the first bytes: write until the error shows.
    for (int attempt = 0; attempt < 3 && !(result && *result); ++attempt) {
      result.reset();
      AsyncWriteHeadAndBody(c.server, c.ioc.get_executor(), head, std::string_view(body, size),
                            file, [&](boost::system::error_code ec, size_t) { result = ec; });
      c.ioc.restart();
      c.ioc.run();
    }
    ASSERT_TRUE(result.has_value());
    EXPECT_TRUE(*result == net::error::broken_pipe || *result == net::error::connection_reset)
        << result->message();
    pool.Free(body, size);
  }
}

}  // namespace
}  // namespace planet::server
