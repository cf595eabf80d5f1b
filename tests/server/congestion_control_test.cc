// The listener's congestion control (congestion_control.h): what an accepted connection gets.
#include "congestion_control.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "test_client.h"

namespace planet::server {
namespace {

using testing::QuietLogger;
using testing::StartServer;
using testing::TestConfig;

std::string SystemDefault() {
  std::ifstream in("/proc/sys/net/ipv4/tcp_congestion_control");
  std::string name;
  in >> name;
  return name;
}

// A listener on 127.0.0.1 (any port) with `choice` applied before listen, a connection to it, and
// the congestion control of the accepted side; or the status ApplyCongestionControl gave.
struct Accepted {
  generator::Status status;
  std::string congestion_control;
};

// `before`: an algorithm the listener has first, as if it were the system's ("": none).
Accepted AcceptWith(std::string_view choice, bool loopback, std::string_view before = "") {
  Accepted result;
  const int listener = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  EXPECT_GE(listener, 0);
  if (!before.empty()) {
    EXPECT_TRUE(ApplyCongestionControl(listener, before, false).ok());
  }
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::bind(listener, reinterpret_cast<sockaddr*>(&address), sizeof(address)), 0);
  result.status = ApplyCongestionControl(listener, choice, loopback);
  socklen_t size = sizeof(address);
  EXPECT_EQ(::getsockname(listener, reinterpret_cast<sockaddr*>(&address), &size), 0);
  EXPECT_EQ(::listen(listener, 4), 0);
  const int client = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  EXPECT_EQ(::connect(client, reinterpret_cast<sockaddr*>(&address), sizeof(address)), 0);
  const int accepted = ::accept4(listener, nullptr, nullptr, SOCK_CLOEXEC);
  EXPECT_GE(accepted, 0);
  result.congestion_control = CongestionControlOf(accepted);
  ::close(accepted);
  ::close(client);
  ::close(listener);
  return result;
}

TEST(CongestionControl, AutoOnALoopbackListenerGivesConnectionsOneThatDoesNotPace) {
  const Accepted accepted = AcceptWith(kCongestionAuto, /*loopback=*/true);
  ASSERT_TRUE(accepted.status.ok());
  // cubic where the kernel has it; reno, built into every kernel, where it does not.
  EXPECT_TRUE(accepted.congestion_control == "cubic" || accepted.congestion_control == "reno")
      << accepted.congestion_control;
}

TEST(CongestionControl, AutoOnALoopbackListenerReplacesBbr) {
  // BBR as the listener's own stands for a system whose default it is (this one may not be).
  if (!AcceptWith("bbr", /*loopback=*/false).status.ok()) GTEST_SKIP() << "no bbr here";
  EXPECT_EQ(AcceptWith("system", /*loopback=*/true, "bbr").congestion_control, "bbr");
  const Accepted accepted = AcceptWith(kCongestionAuto, /*loopback=*/true, "bbr");
  ASSERT_TRUE(accepted.status.ok());
  EXPECT_TRUE(accepted.congestion_control == "cubic" || accepted.congestion_control == "reno")
      << accepted.congestion_control;
  EXPECT_EQ(AcceptWith(kCongestionAuto, /*loopback=*/false, "bbr").congestion_control, "bbr");
}

TEST(CongestionControl, AutoElsewhereKeepsTheSystemDefault) {
  const Accepted accepted = AcceptWith(kCongestionAuto, /*loopback=*/false);
  ASSERT_TRUE(accepted.status.ok());
  EXPECT_EQ(accepted.congestion_control, SystemDefault());
}

TEST(CongestionControl, SystemKeepsTheSystemDefaultEvenOnLoopback) {
  const Accepted accepted = AcceptWith(kCongestionSystem, /*loopback=*/true);
  ASSERT_TRUE(accepted.status.ok());
  EXPECT_EQ(accepted.congestion_control, SystemDefault());
}

TEST(CongestionControl, ANamedAlgorithmIsTheConnectionsOne) {
  // reno is built into every kernel and allowed to every user by default.
  const Accepted accepted = AcceptWith("reno", /*loopback=*/false);
  ASSERT_TRUE(accepted.status.ok()) << accepted.status.message();
  EXPECT_EQ(accepted.congestion_control, "reno");
}

TEST(CongestionControl, AnAlgorithmTheKernelLacksIsAnErrorNamingIt) {
  const Accepted accepted = AcceptWith("no-such-cc", /*loopback=*/true);
  EXPECT_EQ(accepted.status.code(), generator::StatusCode::kInvalidArgument);
  EXPECT_NE(accepted.status.message().find("no-such-cc cannot be used"), std::string::npos)
      << accepted.status.message();
  EXPECT_EQ(accepted.congestion_control, SystemDefault());  // the listener was left as it was
}

TEST(CongestionControl, MalformedNamesAreRefusedWithoutAskingTheKernel) {
  for (const std::string_view name :
       {std::string_view(""), std::string_view("cu bic"), std::string_view("Cubic"),
        std::string_view("../../cubic"), std::string_view("a-name-of-sixteen"),
        std::string_view("cubic\0x", 7)}) {
    const Accepted accepted = AcceptWith(name, /*loopback=*/true);
    EXPECT_EQ(accepted.status.code(), generator::StatusCode::kInvalidArgument) << name;
    EXPECT_NE(accepted.status.message().find("auto, system or"), std::string::npos) << name;
    if (!name.empty()) {
      EXPECT_EQ(accepted.status.message().find(name), std::string::npos) << "not echoed";
    }
  }
}

TEST(CongestionControl, ServerStartRefusesAnAlgorithmTheKernelLacks) {
  ServerConfig config = TestConfig();
  config.congestion_control = "no-such-cc";
  auto server = Server::Start(config, QuietLogger());
  ASSERT_FALSE(server.ok());
  EXPECT_NE(server.status().message().find("congestion control"), std::string::npos);
  config.congestion_control = "reno";
  EXPECT_TRUE(Server::Start(config, QuietLogger()).ok());
}

TEST(CongestionControl, TheServerReportsWhatItsListenerGaveConnections) {
  const auto reported = [](std::string_view choice) {
    ServerConfig config = TestConfig();  // 127.0.0.1
    config.congestion_control = choice;
    auto server = StartServer(config);
    return server ? server->congestion_control() : std::string("(did not start)");
  };
  const std::string automatic = reported(kCongestionAuto);
  EXPECT_TRUE(automatic == "cubic" || automatic == "reno") << automatic;
  EXPECT_EQ(reported(kCongestionSystem), SystemDefault());
  EXPECT_EQ(reported("reno"), "reno");
}

}  // namespace
}  // namespace planet::server
