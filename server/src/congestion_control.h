// Which TCP congestion control the server's connections use (internal).
//
// BBR, the default congestion control of many hosts (this project's benchmark machines among
// them), paces every connection it runs: without the fq qdisc the kernel holds each burst back
// and sends it from a timer (tcp_pace_kick). On loopback there is no link to pace for, and the
// timers cost: on 2 cores, about 3 timer interrupts per 320 KB glb reply and a fifth fewer
// replies per second than with cubic (docs/benchmarks.md, "Pacing on loopback"). A co-located
// client (a caching proxy on the same host, deploy/fleet.sh) is where this matters.
//
// The choice is made on the listening socket, because a connection inherits its congestion
// control from there: switching an accepted connection afterwards would leave its pacing on
// (BBR's start turned it on, and nothing turns it off).
#pragma once

#include <string>
#include <string_view>

#include "planet/generator/status.h"

namespace planet::server {

// The default: cubic (else reno, built into every kernel) on a loopback listener, where pacing
// buys nothing; elsewhere the system's.
inline constexpr std::string_view kCongestionAuto = "auto";
// The system's default everywhere (net.ipv4.tcp_congestion_control).
inline constexpr std::string_view kCongestionSystem = "system";

// Sets the congestion control named by `choice` on `listener` (a TCP socket, before accepting):
// kCongestionAuto, kCongestionSystem, or an algorithm's name (one of
// net.ipv4.tcp_allowed_congestion_control, or any the kernel has when privileged). `loopback`:
// whether the listener's address is a loopback one. Auto never fails (it keeps the system's
// when neither cubic nor reno can be had); a named algorithm the kernel refuses is an
// InvalidArgument saying why.
generator::Status ApplyCongestionControl(int listener, std::string_view choice, bool loopback);

// A TCP socket's congestion control ("" if it cannot be read): what Server::congestion_control
// reports of the listener, and what tests check of accepted connections.
std::string CongestionControlOf(int socket);

}  // namespace planet::server
