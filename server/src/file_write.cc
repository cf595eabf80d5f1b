// The head-and-file write of file_write.h: non-blocking sendmsg, then sendfile or (large bodies)
// vmsplice and splice, waiting on the reactor (async_wait) whenever the socket's send buffer is
// full.
#include "file_write.h"

#include <fcntl.h>
#include <pthread.h>
#include <sys/sendfile.h>
#include <sys/socket.h>
#include <sys/uio.h>

#include <algorithm>
#include <boost/asio/bind_executor.hpp>
#include <boost/asio/post.hpp>
#include <cerrno>
#include <csignal>
#include <memory>
#include <utility>

#include "splice_pipes.h"

namespace planet::server {
namespace {

namespace net = boost::asio;
using boost::system::error_code;

// A write in progress: the parts from memory (the head, and a body sent by copying), then the
// body's file range: by sendfile, or through a pipe (vmsplice of the body's mapped bytes, then
// splice to the socket) for a large one.
struct FileWrite {
  net::ip::tcp::socket& socket;
  net::any_io_executor executor;
  std::array<net::const_buffer, 5> parts;
  size_t parts_left = 0;  // bytes of `parts` not yet written
  SendMemory::FileRange body;
  size_t body_left = 0;            // bytes of the body not yet written to the socket
  const char* unpiped = nullptr;   // the body's next byte not yet in the pipe (the mapping)
  std::optional<SplicePipe> pipe;  // while the body goes through one
  size_t in_pipe = 0;              // bytes in the pipe, not yet spliced to the socket
  size_t written = 0;
  std::function<void(error_code, size_t)> done;
};

void Finish(const std::shared_ptr<FileWrite>& w, error_code ec) {
  net::post(w->executor, [w, ec] { w->done(ec, w->written); });
}

bool WouldBlock(int error) { return error == EAGAIN || error == EWOULDBLOCK; }

// Sends what the socket takes now: false when it must wait for room (or `ec` is set).
bool SendParts(FileWrite& w, error_code& ec) {
  const int fd = w.socket.native_handle();
  size_t total = 0;
  for (const auto& b : w.parts) total += b.size();
  while (w.parts_left > 0) {
    iovec iov[5];
    int count = 0;
    size_t skip = total - w.parts_left;  // bytes of the parts already sent
    for (const auto& b : w.parts) {
      if (skip >= b.size()) {
        skip -= b.size();
        continue;
      }
      iov[count++] = {const_cast<char*>(static_cast<const char*>(b.data())) + skip,
                      b.size() - skip};
      skip = 0;
    }
    msghdr message{};
    message.msg_iov = iov;
    message.msg_iovlen = static_cast<size_t>(count);
    const int more = w.body_left > 0 ? MSG_MORE : 0;
    const ssize_t n = ::sendmsg(fd, &message, more | MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (!WouldBlock(errno)) ec = error_code(errno, boost::system::system_category());
      return false;
    }
    w.parts_left -= static_cast<size_t>(n);
    w.written += static_cast<size_t>(n);
  }
  return true;
}

// The body's bytes that have left the pipe for the socket: `n` more.
void BodyWritten(FileWrite& w, size_t n) {
  w.body.offset += n;
  w.body_left -= n;
  w.written += n;
}

// SendBody through the pipe: false when it must wait for room (or `ec` is set), or when the pipe
// takes no more of the body (then w.pipe is gone and the rest goes by sendfile).
bool SpliceBody(FileWrite& w, error_code& ec) {
  const int fd = w.socket.native_handle();
  while (w.body_left > 0) {
    if (w.in_pipe == 0) {
      // An empty pipe takes up to its capacity; it may refuse (memory): the rest is sendfile's.
      iovec iov{const_cast<char*>(w.unpiped), std::min(w.body_left, kSplicePipeBytes)};
      const ssize_t n = ::vmsplice(w.pipe->write_end(), &iov, 1, SPLICE_F_NONBLOCK);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        w.pipe.reset();
        return false;
      }
      w.unpiped += n;
      w.in_pipe = static_cast<size_t>(n);
    }
    const unsigned more = w.body_left > w.in_pipe ? SPLICE_F_MORE : 0;
    const ssize_t n =
        ::splice(w.pipe->read_end(), nullptr, fd, nullptr, w.in_pipe, SPLICE_F_NONBLOCK | more);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (!WouldBlock(errno)) ec = error_code(errno, boost::system::system_category());
      return false;
    }
    if (n == 0) {  // an empty pipe: cannot happen with w.in_pipe > 0
      ec = net::error::make_error_code(net::error::misc_errors::eof);
      return false;
    }
    w.in_pipe -= static_cast<size_t>(n);
    BodyWritten(w, static_cast<size_t>(n));
  }
  SplicePipe::Recycle(std::move(*w.pipe));  // empty now
  w.pipe.reset();
  return true;
}

bool SendBody(FileWrite& w, error_code& ec) {
  if (w.pipe) {
    if (SpliceBody(w, ec)) return true;
    if (ec || w.pipe) return false;  // failed, or waiting for room
  }
  const int fd = w.socket.native_handle();
  while (w.body_left > 0) {
    off_t offset = static_cast<off_t>(w.body.offset);
    const ssize_t n = ::sendfile(fd, w.body.fd, &offset, w.body_left);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (!WouldBlock(errno)) ec = error_code(errno, boost::system::system_category());
      return false;
    }
    if (n == 0) {  // the file ends before the range: cannot happen for a block in use
      ec = net::error::make_error_code(net::error::misc_errors::eof);
      return false;
    }
    BodyWritten(w, static_cast<size_t>(n));
  }
  return true;
}

// What the socket takes now: kDone, kFailed (`ec`) or kPending (it must drain first).
WriteStart SendNow(FileWrite& w, error_code& ec) {
  if (SendParts(w, ec) && SendBody(w, ec)) return WriteStart::kDone;
  return ec ? WriteStart::kFailed : WriteStart::kPending;
}

void Continue(const std::shared_ptr<FileWrite>& w) {
  w->socket.async_wait(net::socket_base::wait_write,
                       net::bind_executor(w->executor, [w](error_code wait_error) {
                         if (wait_error) return Finish(w, wait_error);
                         error_code ec;
                         if (SendNow(*w, ec) == WriteStart::kPending) return Continue(w);
                         Finish(w, ec);
                       }));
}

}  // namespace

void BlockBrokenPipeSignal() {
  sigset_t pipe;
  sigemptyset(&pipe);
  sigaddset(&pipe, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe, nullptr);
}

WriteStart WriteHeadAndBody(net::ip::tcp::socket& socket, const net::any_io_executor& executor,
                            const std::array<net::const_buffer, 4>& head, std::string_view body,
                            std::optional<SendMemory::FileRange> body_file, size_t& written,
                            error_code& ec, std::function<void(error_code, size_t)> done) {
  FileWrite w{socket, {}, {}, 0, {}, 0, nullptr, {}, 0, 0, {}};  // the executor: below
  for (size_t i = 0; i < head.size(); ++i) w.parts[i] = head[i];
  if (body_file) {
    w.body = *body_file;
    w.body_left = body.size();
    w.unpiped = body.data();
    if (body.size() >= kSpliceMinBytes) w.pipe = SplicePipe::Lease();  // none: sendfile
  } else {
    w.parts[4] = net::buffer(body.data(), body.size());
  }
  for (const auto& b : w.parts) w.parts_left += b.size();
  // sendfile has no MSG_DONTWAIT; asio's own operations are unaffected. (non_blocking() is the
  // socket's remembered mode: no system call.)
  if (!socket.non_blocking()) socket.non_blocking(true, ec);
  const WriteStart start = ec ? WriteStart::kFailed : SendNow(w, ec);
  written = w.written;
  if (start != WriteStart::kPending) return start;
  w.executor = executor;
  w.done = std::move(done);
  Continue(std::make_shared<FileWrite>(std::move(w)));
  return start;
}

void AsyncWriteHeadAndBody(net::ip::tcp::socket& socket, const net::any_io_executor& executor,
                           const std::array<net::const_buffer, 4>& head, std::string_view body,
                           std::optional<SendMemory::FileRange> body_file,
                           std::function<void(error_code, size_t)> done) {
  size_t written = 0;
  error_code ec;
  // `done` is kept for the pending case only; when the write ends at once it is posted here.
  auto shared_done = std::make_shared<std::function<void(error_code, size_t)>>(std::move(done));
  const WriteStart start =
      WriteHeadAndBody(socket, executor, head, body, body_file, written, ec,
                       [shared_done](error_code e, size_t n) { (*shared_done)(e, n); });
  if (start == WriteStart::kPending) return;
  net::post(executor, [shared_done, ec, written] { (*shared_done)(ec, written); });
}

}  // namespace planet::server
