// Hostile load, bounded, on loopback: 2,000 slow-loris connections — each sends half a request
// header and then one byte a second, and reconnects as soon as it is dropped — against a server
// with the default 1,024 connection slots and timeouts. Meanwhile new clients must still get
// /healthz and a cached tile, and a client kept alive from before the attack must be unaffected.
// Then the same kind of flood on few slots, which turns them over in milliseconds. The latencies
// are printed (docs/benchmarks.md quotes them); the tests assert only that every attempt was
// answered, never a time.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <boost/asio.hpp>
#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>
#include <vector>

#include "test_client.h"

namespace planet::server::testing {
namespace {

constexpr int kSlowConnections = 2000;
constexpr auto kAttack = std::chrono::seconds(10);

// The attacker: its own thread and io_context, kSlowConnections sockets.
class SlowLoris {
 public:
  SlowLoris(uint16_t port, int connections)
      : endpoint_(net::ip::make_address("127.0.0.1"), port), guard_(ioc_.get_executor()) {
    for (int i = 0; i < connections; ++i)
      connections_.push_back(std::make_unique<Connection>(ioc_));
    for (auto& c : connections_) Connect(*c);
    thread_ = std::thread([this] { ioc_.run(); });
  }
  ~SlowLoris() {
    ioc_.stop();
    thread_.join();
  }
  uint64_t connects() const { return connects_.load(); }

 private:
  struct Connection {
    explicit Connection(net::io_context& ioc) : socket(ioc), timer(ioc) {}
    tcp::socket socket;
    net::steady_timer timer;
    uint64_t generation = 0;  // handlers of an earlier socket are ignored
    char sink[256];
  };

  void Connect(Connection& c) {
    const uint64_t generation = ++c.generation;
    beast::error_code ignored;
    c.socket.close(ignored);
    c.socket = tcp::socket(ioc_);
    c.socket.async_connect(endpoint_, [this, &c, generation](beast::error_code ec) {
      if (generation != c.generation) return;
      if (ec) return Reconnect(c, generation);
      connects_.fetch_add(1);
      static constexpr std::string_view kStart =
          "GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ";
      net::async_write(c.socket, net::buffer(kStart),
                       [this, &c, generation](beast::error_code e, size_t) {
                         if (generation != c.generation) return;
                         if (e) return Reconnect(c, generation);
                         Drip(c, generation);
                       });
      // Anything from the server (an answer, end of stream, a reset) ends this socket.
      c.socket.async_read_some(
          net::buffer(c.sink),
          [this, &c, generation](beast::error_code, size_t) { Reconnect(c, generation); });
    });
  }
  void Drip(Connection& c, uint64_t generation) {
    c.timer.expires_after(std::chrono::seconds(1));
    c.timer.async_wait([this, &c, generation](beast::error_code ec) {
      if (ec || generation != c.generation) return;
      net::async_write(c.socket, net::buffer("a", 1),
                       [this, &c, generation](beast::error_code e, size_t) {
                         if (generation != c.generation) return;
                         if (e) return Reconnect(c, generation);
                         Drip(c, generation);
                       });
    });
  }
  void Reconnect(Connection& c, uint64_t generation) {
    if (generation != c.generation) return;
    c.timer.cancel();
    Connect(c);
  }

  net::io_context ioc_;
  tcp::endpoint endpoint_;
  net::executor_work_guard<net::io_context::executor_type> guard_;
  std::vector<std::unique_ptr<Connection>> connections_;
  std::atomic<uint64_t> connects_{0};
  std::thread thread_;
};

// Why a GET of `target` on `client`'s connection got no 200; empty when it did.
std::string WhyNotServed(Client& client, const std::string& target) {
  if (!client.connected()) return "connect: " + client.connect_error().message();
  Response r;
  if (const auto ec = client.Send("GET", target)) return target + " send: " + ec.message();
  if (const auto ec = client.Read(r)) return target + " read: " + ec.message();
  if (r.result_int() != 200) return target + " status " + std::to_string(r.result_int());
  return "";
}

double Seconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

TEST(SlowClients, TwoThousandSlowLorisConnectionsLockOutNeitherNewNorKeptAliveClients) {
  ServerConfig config = TestConfig();  // the default slots (1,024) and timeouts
  auto server = StartServer(config);
  ASSERT_NE(server, nullptr);
  rlimit files{};
  ASSERT_EQ(getrlimit(RLIMIT_NOFILE, &files), 0);  // raised by Server::Start
  if (files.rlim_cur < 2 * kSlowConnections + config.max_connections + 256) {
    GTEST_SKIP() << "needs more open files than the limit " << files.rlim_cur;
  }
  const uint16_t port = server->port();
  const std::string tile = "/v1/planets/0/tiles/CT.fpt?depth=3";
  ASSERT_EQ(Fetch(port, tile).result_int(), 200u);  // cached from here on
  Client kept(port);
  ASSERT_EQ(kept.Get("/healthz").result_int(), 200u);

  SlowLoris attack(port, kSlowConnections);
  std::this_thread::sleep_for(std::chrono::seconds(1));  // the slots fill up
  // The kept-alive client, on its own thread: a request every half second on its connection.
  std::atomic<bool> stop{false};
  int kept_requests = 0, kept_failures = 0;
  std::thread kept_alive([&] {
    while (!stop.load()) {
      ++kept_requests;
      Response r;
      if (kept.Send("GET", "/healthz") || kept.Read(r) || r.result_int() != 200) ++kept_failures;
      std::this_thread::sleep_for(milliseconds(500));
    }
  });
  std::vector<double> latencies;
  int refused = 0;
  std::string failures;  // how each client that was not served failed
  const auto end = std::chrono::steady_clock::now() + kAttack;
  while (std::chrono::steady_clock::now() < end) {
    const auto start = std::chrono::steady_clock::now();
    Client client(port);
    std::string failure = WhyNotServed(client, "/healthz");
    if (failure.empty()) failure = WhyNotServed(client, tile);
    const double seconds = Seconds(std::chrono::steady_clock::now() - start);
    latencies.push_back(seconds);
    if (!failure.empty()) {
      ++refused;
      failures += "  after " + std::to_string(seconds) + " s, " + failure + "\n";
    }
    std::this_thread::sleep_for(milliseconds(100));
  }
  stop = true;
  kept_alive.join();
  const uint64_t connects = attack.connects();
  const double reclaimed =
      ScrapeMetric(port, "planet_http_connections_closed_total{reason=\"reclaimed\"}");

  std::sort(latencies.begin(), latencies.end());
  const size_t within = static_cast<size_t>(
      std::lower_bound(latencies.begin(), latencies.end(), 1.0) - latencies.begin());
  const auto at = [&](double q) {
    const auto n = static_cast<double>(latencies.size());
    return latencies[std::min(latencies.size() - 1, static_cast<size_t>(q * n))];
  };
  std::printf(
      "slow clients: %d slow connections (%llu connects), %zu new clients (/healthz + cached "
      "tile): %zu within 1 s (%.1f %%), p50 %.3f s, p99 %.3f s, max %.3f s, %d not served; "
      "kept-alive client: %d requests, %d failed; %.0f slots reclaimed\n",
      kSlowConnections, static_cast<unsigned long long>(connects), latencies.size(), within,
      100.0 * static_cast<double>(within) / static_cast<double>(latencies.size()), at(0.5),
      at(0.99), latencies.back(), refused, kept_requests, kept_failures, reclaimed);
  EXPECT_EQ(refused, 0) << failures;
  EXPECT_EQ(kept_failures, 0);
  EXPECT_GT(connects, static_cast<uint64_t>(kSlowConnections));  // they were dropped, and came back
  EXPECT_GT(reclaimed, 0.0);
}

// Three reconnecting slow clients for every slot: with nothing to stop it, the flood turns a slot
// over in (slots / accepts per second), a millisecond or two here, sooner than a new client's
// request arrives or a loaded server reads it. Every new client must still be served: a
// connection gives up its slot only after kReclaimGrace, and not once its request has arrived.
TEST(SlowClients, UnderAReconnectFloodOnFewSlotsEveryNewClientIsServed) {
  ServerConfig config = TestConfig();
  config.max_connections = 16;
  auto server = StartServer(config);
  ASSERT_NE(server, nullptr);
  const uint16_t port = server->port();
  SlowLoris attack(port, 48);
  std::this_thread::sleep_for(milliseconds(500));  // the slots fill, and turn over
  int served = 0;
  double slowest = 0;
  std::string failures;
  constexpr int kClients = 30;
  for (int i = 0; i < kClients; ++i) {
    const auto start = std::chrono::steady_clock::now();
    Client client(port);
    const std::string failure = WhyNotServed(client, "/healthz");
    slowest = std::max(slowest, Seconds(std::chrono::steady_clock::now() - start));
    if (failure.empty()) {
      ++served;
    } else {
      failures += "  " + failure + "\n";
    }
  }
  const double reclaimed =
      ScrapeMetric(port, "planet_http_connections_closed_total{reason=\"reclaimed\"}");
  std::printf(
      "reconnect flood: 48 slow connections (%llu connects) on 16 slots, %d new clients "
      "(/healthz): %d served, the slowest in %.3f s; %.0f slots reclaimed\n",
      static_cast<unsigned long long>(attack.connects()), kClients, served, slowest, reclaimed);
  EXPECT_EQ(served, kClients) << failures;
  EXPECT_GT(reclaimed, 16.0 * 4);  // the slots did turn over
}

}  // namespace
}  // namespace planet::server::testing
