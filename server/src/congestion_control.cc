// The congestion control of congestion_control.h: TCP_CONGESTION (tcp(7)) on the listener.
#include "congestion_control.h"

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <cerrno>
#include <cstring>

namespace planet::server {
namespace {

using generator::Status;

// The kernel's limit on an algorithm's name (TCP_CA_NAME_MAX).
constexpr size_t kNameMax = 16;

// 0, or the errno of the refusal.
int Set(int socket, std::string_view name) {
  if (::setsockopt(socket, IPPROTO_TCP, TCP_CONGESTION, name.data(),
                   static_cast<socklen_t>(name.size())) == 0) {
    return 0;
  }
  return errno;
}

bool IsAlgorithmName(std::string_view name) {
  if (name.empty() || name.size() >= kNameMax) return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

Status ApplyCongestionControl(int listener, std::string_view choice, bool loopback) {
  if (choice == kCongestionSystem) return Status::Ok();
  if (choice == kCongestionAuto) {
    if (loopback && Set(listener, "cubic") != 0) Set(listener, "reno");
    return Status::Ok();
  }
  if (!IsAlgorithmName(choice)) {
    return Status::InvalidArgument(
        "congestion control must be auto, system or an algorithm's name (letters, digits, _ "
        "and -, at most 15)");
  }
  if (const int error = Set(listener, choice); error != 0) {
    // ENOENT: no such algorithm; EPERM: not in net.ipv4.tcp_allowed_congestion_control.
    return Status::InvalidArgument("congestion control " + std::string(choice) +
                                   " cannot be used: " + std::strerror(error));
  }
  return Status::Ok();
}

std::string CongestionControlOf(int socket) {
  char name[kNameMax] = {};
  socklen_t size = sizeof(name);
  if (::getsockopt(socket, IPPROTO_TCP, TCP_CONGESTION, name, &size) != 0) return "";
  return std::string(name, ::strnlen(name, size));
}

}  // namespace planet::server
