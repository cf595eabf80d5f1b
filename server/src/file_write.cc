// The head-and-file write of file_write.h: non-blocking sendmsg and sendfile, waiting on the
// reactor (async_wait) whenever the socket's send buffer is full.
#include "file_write.h"

#include <pthread.h>
#include <sys/sendfile.h>
#include <sys/socket.h>
#include <sys/uio.h>

#include <boost/asio/bind_executor.hpp>
#include <boost/asio/post.hpp>
#include <cerrno>
#include <csignal>
#include <memory>

namespace planet::server {
namespace {

namespace net = boost::asio;
using boost::system::error_code;

struct FileWrite {
  net::ip::tcp::socket& socket;
  net::any_io_executor executor;
  std::array<net::const_buffer, 4> head;
  size_t head_left = 0;
  SendMemory::FileRange body;
  size_t body_left = 0;
  size_t written = 0;
  std::function<void(error_code, size_t)> done;
};

void Finish(const std::shared_ptr<FileWrite>& w, error_code ec) {
  net::post(w->executor, [w, ec] { w->done(ec, w->written); });
}

bool WouldBlock(int error) { return error == EAGAIN || error == EWOULDBLOCK; }

// Sends what the socket takes now: false when it must wait for room (or `ec` is set).
bool SendHead(FileWrite& w, error_code& ec) {
  const int fd = w.socket.native_handle();
  while (w.head_left > 0) {
    iovec iov[4];
    int count = 0;
    size_t skip = 0;
    for (const auto& b : w.head) skip += b.size();
    skip -= w.head_left;  // bytes of the head already sent
    for (const auto& b : w.head) {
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
    w.head_left -= static_cast<size_t>(n);
    w.written += static_cast<size_t>(n);
  }
  return true;
}

bool SendBody(FileWrite& w, error_code& ec) {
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
    w.body.offset += static_cast<uint64_t>(n);
    w.body_left -= static_cast<size_t>(n);
    w.written += static_cast<size_t>(n);
  }
  return true;
}

void Continue(const std::shared_ptr<FileWrite>& w) {
  error_code ec;
  if (SendHead(*w, ec) && SendBody(*w, ec)) return Finish(w, {});
  if (ec) return Finish(w, ec);
  w->socket.async_wait(net::socket_base::wait_write,
                       net::bind_executor(w->executor, [w](error_code wait_error) {
                         if (wait_error) return Finish(w, wait_error);
                         Continue(w);
                       }));
}

}  // namespace

void BlockBrokenPipeSignal() {
  sigset_t pipe;
  sigemptyset(&pipe);
  sigaddset(&pipe, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe, nullptr);
}

void AsyncWriteHeadAndFile(net::ip::tcp::socket& socket, const net::any_io_executor& executor,
                           const std::array<net::const_buffer, 4>& head, SendMemory::FileRange body,
                           size_t body_bytes, std::function<void(error_code, size_t)> done) {
  auto w = std::make_shared<FileWrite>(
      FileWrite{socket, executor, head, 0, body, body_bytes, 0, std::move(done)});
  for (const auto& b : head) w->head_left += b.size();
  error_code ec;
  // sendfile has no MSG_DONTWAIT; asio's own operations are unaffected. (non_blocking() is the
  // socket's remembered mode: no system call.)
  if (!socket.non_blocking()) socket.non_blocking(true, ec);
  if (ec) return Finish(w, ec);
  Continue(w);
}

}  // namespace planet::server
