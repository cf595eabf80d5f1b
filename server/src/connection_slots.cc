// Whether a waiting connection's request has arrived, for the reclaim of its slot
// (connection_slots.h).
#include "connection_slots.h"

#include <sys/socket.h>
#include <sys/types.h>

#include <cstring>
#include <memory>

namespace planet::server {

namespace {

constexpr std::string_view kHeadEnd = "\r\n\r\n";

}  // namespace

bool RequestHeadArrived(int socket, std::string_view buffered, size_t max_head_bytes) {
  if (buffered.find(kHeadEnd) != std::string_view::npos) return true;
  if (buffered.size() >= max_head_bytes) return false;
  // The blank line may begin in the bytes read and end in those waiting: keep their last three.
  // (Not zero-filled: under a flood this runs for every slot asked for.)
  const size_t kept = std::min(buffered.size(), kHeadEnd.size() - 1);
  const size_t wanted = max_head_bytes - buffered.size();
  const auto bytes = std::make_unique_for_overwrite<char[]>(kept + wanted);
  std::memcpy(bytes.get(), buffered.data() + buffered.size() - kept, kept);
  const ssize_t n = ::recv(socket, bytes.get() + kept, wanted, MSG_PEEK | MSG_DONTWAIT);
  if (n <= 0) return false;  // nothing waiting, the end of the stream, or an error
  const std::string_view seen(bytes.get(), kept + static_cast<size_t>(n));
  return seen.find(kHeadEnd) != std::string_view::npos;
}

}  // namespace planet::server
