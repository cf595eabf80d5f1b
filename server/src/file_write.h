// A reply written as a head from memory and a body from a file with sendfile(2): the body's
// pages go to the socket by reference, not copied from user memory, as nginx sends static
// files. Used for cached tiles, whose bytes live in send memory's file (send_memory.h); a
// cached tile's whole reply (CachedTile::reply) is such a body with an empty head. Bodies from
// kSpliceMinBytes go by reference too, but through a pipe (splice_pipes.h): cheaper. (The server
// passes a file only with kSpliceMinBytes or more, http_session.h, so sendfile is what its
// bodies take when no pipe can be had.)
#pragma once

#include <array>
#include <boost/asio/any_io_executor.hpp>
#include <boost/asio/buffer.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/system/error_code.hpp>
#include <cstddef>
#include <functional>
#include <optional>
#include <string_view>

#include "send_memory.h"

namespace planet::server {

// sendfile(2) raises SIGPIPE when the peer has gone (it has no MSG_NOSIGNAL), which would end
// the process: every thread that runs WriteHeadAndBody's blocks it first with this
// (the server's own I/O threads do). The write then fails with EPIPE as a send does.
void BlockBrokenPipeSignal();

enum class WriteStart {
  kDone,     // everything is written
  kFailed,   // the write failed (the peer is gone): `ec` tells why
  kPending,  // the socket is full: the rest follows as it drains, then `done` is called
};

// Writes every byte of `head` (in order), then the body to `socket`: `body`'s bytes from memory
// in the same sendmsg as the head, or — when `body_file` is set — body.size() bytes of that file
// range with sendfile (the head then goes with MSG_MORE, so head and body leave in full
// segments; `body`'s bytes are not read), or from kSpliceMinBytes the pages of `body` (which
// must then be the mapping of that file range) through a pipe, by vmsplice and splice. As much as
// the socket takes is written within the call: kDone or kFailed, with `written` (bytes written) and
// `ec` set and `done` never called; else kPending, and the rest is written as the socket drains
// (socket.async_wait), then done(error, bytes written in all) is called on `executor`. Cancel the
// socket to abandon a pending write (`done` then gets operation_aborted); there is no timeout of
// its own.
//
// Preconditions: the head's buffers, `body` and the file range stay valid until the write ends;
// no other write is in progress on the socket.
WriteStart WriteHeadAndBody(boost::asio::ip::tcp::socket& socket,
                            const boost::asio::any_io_executor& executor,
                            const std::array<boost::asio::const_buffer, 4>& head,
                            std::string_view body, std::optional<SendMemory::FileRange> body_file,
                            size_t& written, boost::system::error_code& ec,
                            std::function<void(boost::system::error_code, size_t)> done);

// WriteHeadAndBody that always ends in `done` on `executor`, never from within this call.
void AsyncWriteHeadAndBody(boost::asio::ip::tcp::socket& socket,
                           const boost::asio::any_io_executor& executor,
                           const std::array<boost::asio::const_buffer, 4>& head,
                           std::string_view body, std::optional<SendMemory::FileRange> body_file,
                           std::function<void(boost::system::error_code, size_t)> done);

}  // namespace planet::server
