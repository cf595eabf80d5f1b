// A reply written as a head from memory and a body from a file with sendfile(2): the body's
// pages go to the socket by reference, not copied from user memory, as nginx sends static
// files. Used for cached tiles, whose bytes live in send memory's file (send_memory.h).
#pragma once

#include <array>
#include <boost/asio/any_io_executor.hpp>
#include <boost/asio/buffer.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/system/error_code.hpp>
#include <cstddef>
#include <functional>

#include "send_memory.h"

namespace planet::server {

// sendfile(2) raises SIGPIPE when the peer has gone (it has no MSG_NOSIGNAL), which would end
// the process: every thread that runs AsyncWriteHeadAndFile's handlers blocks it first with this
// (the server's own I/O threads do). The write then fails with EPIPE as a send does.
void BlockBrokenPipeSignal();

// Writes every byte of `head` (in order), then `body_bytes` bytes of `body`'s file from its
// offset, to `socket`; then calls `done(error, bytes written)` on `executor`, never from within
// this call. The head is sent with MSG_MORE, so head and body leave in full segments. Waits for
// the socket to drain with socket.async_wait (cancel the socket to abandon the write: `done`
// then gets operation_aborted); there is no timeout of its own.
//
// Preconditions: the head's buffers and the file range stay valid until `done`; no other write
// is in progress on the socket.
void AsyncWriteHeadAndFile(boost::asio::ip::tcp::socket& socket,
                           const boost::asio::any_io_executor& executor,
                           const std::array<boost::asio::const_buffer, 4>& head,
                           SendMemory::FileRange body, size_t body_bytes,
                           std::function<void(boost::system::error_code, size_t)> done);

}  // namespace planet::server
