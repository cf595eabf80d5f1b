// Clean shutdown: the planet-server binary drains in-flight requests on SIGTERM and SIGINT and
// exits 0; in process, Server::Shutdown() does the same.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <regex>
#include <thread>

#include "planet/proto/formats.h"
#include "test_client.h"

extern char** environ;

namespace planet::server::testing {
namespace {

// planet-server as a child process, its stdout and stderr collected by a thread.
class ServerProcess {
 public:
  explicit ServerProcess(std::vector<std::string> args) {
    args.insert(args.begin(), {PLANET_SERVER_BINARY, "--port", "0", "--no-prewarm"});
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) return;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    close(fds[1]);
    reader_ = std::thread([this, fd = fds[0]] {
      char chunk[4096];
      ssize_t n;
      while ((n = read(fd, chunk, sizeof chunk)) > 0) {
        std::lock_guard lock(mutex_);
        log_.append(chunk, static_cast<size_t>(n));
        changed_.notify_all();
      }
      close(fd);
      std::lock_guard lock(mutex_);
      eof_ = true;
      changed_.notify_all();
    });
  }
  ~ServerProcess() {
    if (pid_ > 0 && !exit_status_) {
      kill(pid_, SIGKILL);
      int status = 0;
      waitpid(pid_, &status, 0);
    }
    if (reader_.joinable()) reader_.join();
  }

  bool started() const { return pid_ > 0; }

  // The port of the "listening on http://127.0.0.1:PORT/" line; 0 if none came.
  uint16_t WaitForPort() {
    static const std::regex kListening(R"(listening on http://127\.0\.0\.1:(\d+)/)");
    std::unique_lock lock(mutex_);
    std::smatch match;
    changed_.wait_for(lock, std::chrono::seconds(30),
                      [&] { return std::regex_search(log_, match, kListening) || eof_; });
    return match.empty() ? 0 : static_cast<uint16_t>(std::stoi(match[1].str()));
  }

  void Signal(int signal) { kill(pid_, signal); }

  // The exit code (or 128 + the signal that killed it); nullopt if still running after `timeout`.
  std::optional<int> WaitForExit(milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!exit_status_ && std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exit_status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      } else {
        std::this_thread::sleep_for(milliseconds(10));
      }
    }
    return exit_status_;
  }

  std::string Log() {
    std::lock_guard lock(mutex_);
    return log_;
  }

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_status_;
  std::thread reader_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::string log_;
  bool eof_ = false;
};

// Waits until at least `n` requests are being answered (not counting the one asking).
bool WaitForInFlight(uint16_t port, int n) {
  for (int i = 0; i < 2000; ++i) {
    const Response r = Fetch(port, "/metrics", {{"Connection", "close"}});
    if (MetricValue(r.body(), "planet_http_in_flight_requests") >= n + 1) return true;
    std::this_thread::sleep_for(milliseconds(2));
  }
  return false;
}

class SignalTest : public ::testing::TestWithParam<int> {};

TEST_P(SignalTest, DrainsInFlightRequestsAndExitsZero) {
  ServerProcess process({"--workers", "1", "--threads", "2", "--log-level", "info"});
  ASSERT_TRUE(process.started());
  const uint16_t port = process.WaitForPort();
  ASSERT_NE(port, 0) << process.Log();

  // Cold depth-8 tiles on one worker: each takes a while, and they queue behind each other.
  constexpr int kSlow = 4;
  std::vector<std::unique_ptr<Client>> clients;
  for (int i = 0; i < kSlow; ++i) {
    clients.push_back(std::make_unique<Client>(port));
    ASSERT_FALSE(clients.back()->Send(
        "GET", "/v1/planets/" + std::to_string(600 + i) + "/tiles/C.fpt?depth=8&skirts=1"));
  }
  ASSERT_TRUE(WaitForInFlight(port, kSlow));
  process.Signal(GetParam());

  for (int i = 0; i < kSlow; ++i) {
    SCOPED_TRACE(i);
    Response r;
    ASSERT_FALSE(clients[static_cast<size_t>(i)]->Read(r)) << process.Log();
    EXPECT_EQ(r.result_int(), 200u);
    EXPECT_FALSE(r.keep_alive());  // draining: the connection closes after its reply
    auto decoded = proto::Decode(r.body());
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    EXPECT_EQ(decoded->facts.depth, 8);
    EXPECT_TRUE(clients[static_cast<size_t>(i)]->WaitClosed(kIoTimeout));
  }
  EXPECT_EQ(process.WaitForExit(kIoTimeout), std::optional<int>(0)) << process.Log();
  // The request lines are logged as the replies are written: some after the signal.
  const std::string log = process.Log();
  const size_t draining = log.find("draining");
  ASSERT_NE(draining, std::string::npos) << log;
  EXPECT_NE(log.find("/tiles/C.fpt?depth=8&skirts=1 200", draining), std::string::npos) << log;
  EXPECT_NE(log.find("stopped", draining), std::string::npos) << log;
}

INSTANTIATE_TEST_SUITE_P(SigtermAndSigint, SignalTest, ::testing::Values(SIGTERM, SIGINT),
                         [](const auto& test) {
                           return std::string(test.param == SIGTERM ? "SIGTERM" : "SIGINT");
                         });

TEST(Shutdown, IdleConnectionsDoNotHoldUpTheExit) {
  ServerProcess process({"--idle-timeout-ms", "600000", "--header-timeout-ms", "600000",
                         "--drain-timeout-ms", "600000"});
  ASSERT_TRUE(process.started());
  const uint16_t port = process.WaitForPort();
  ASSERT_NE(port, 0) << process.Log();
  Client idle(port), silent(port);
  ASSERT_EQ(idle.Get("/healthz").result_int(), 200u);
  ASSERT_TRUE(silent.connected());
  ASSERT_FALSE(silent.SendRaw("GET /healthz HTTP/1.1\r\n"));  // half a request
  std::this_thread::sleep_for(milliseconds(100));
  process.Signal(SIGTERM);
  EXPECT_TRUE(idle.WaitClosed(milliseconds(30000)));
  EXPECT_TRUE(silent.WaitClosed(milliseconds(30000)));
  EXPECT_EQ(process.WaitForExit(milliseconds(30000)), std::optional<int>(0)) << process.Log();
}

TEST(Shutdown, TheDrainTimeoutBoundsTheWait) {
  ServerProcess process({"--workers", "1", "--drain-timeout-ms", "200"});
  ASSERT_TRUE(process.started());
  const uint16_t port = process.WaitForPort();
  ASSERT_NE(port, 0) << process.Log();
  std::vector<std::unique_ptr<Client>> clients;
  for (int i = 0; i < 6; ++i) {
    clients.push_back(std::make_unique<Client>(port));
    ASSERT_FALSE(clients.back()->Send(
        "GET", "/v1/planets/" + std::to_string(700 + i) + "/tiles/R.glb?depth=8"));
  }
  ASSERT_TRUE(WaitForInFlight(port, 6));
  process.Signal(SIGTERM);
  // Each client gets its tile or a closed connection, never a hang; the process exits 0.
  for (auto& client : clients) {
    Response r;
    if (!client->Read(r)) {
      EXPECT_EQ(r.result_int(), 200u);
    }
  }
  EXPECT_EQ(process.WaitForExit(kIoTimeout), std::optional<int>(0)) << process.Log();
}

TEST(Shutdown, InProcessShutdownFinishesTheRequestInFlight) {
  auto server = StartServer();
  ASSERT_NE(server, nullptr);
  std::atomic<bool> generating{false}, release{false};
  server->tiles().SetGenerationHookForTesting([&](const TileKey&) {
    generating = true;
    for (int i = 0; i < 2000 && !release.load(); ++i) std::this_thread::sleep_for(milliseconds(5));
  });
  Client client(server->port());
  ASSERT_FALSE(client.Send("GET", "/v1/planets/61/tiles/L.drc?depth=3"));
  for (int i = 0; i < 2000 && !generating.load(); ++i) std::this_thread::sleep_for(milliseconds(5));
  ASSERT_TRUE(generating.load());
  server->Shutdown();
  server->Shutdown();  // idempotent
  std::this_thread::sleep_for(milliseconds(100));
  EXPECT_FALSE(Client(server->port()).connected());  // no longer accepting
  release = true;
  Response r;
  ASSERT_FALSE(client.Read(r));
  EXPECT_EQ(r.result_int(), 200u);
  EXPECT_FALSE(r.keep_alive());
  server->Wait();
  EXPECT_TRUE(client.WaitClosed(kIoTimeout));
}

}  // namespace
}  // namespace planet::server::testing
