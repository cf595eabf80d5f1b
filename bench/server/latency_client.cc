// The client of the cold-tile latency benchmark (bench/server/cold.sh, docs/benchmarks.md
// "Server"): GETs each target in turn on one kept-alive connection to 127.0.0.1 and prints how
// long each reply took, from the request's send to the reply's last byte.
//
//   latency_client PORT spin|block TARGET...
//
// Prints one line per target: target, microseconds, status, body bytes. Exits 1 when a reply is
// not 200 or the connection fails.
//
// Why "spin": the reference the server is measured against (tile_time) never waits for anything,
// and on a paravirtualised VM a client that sleeps until its reply arrives pays its own CPU's
// wake-up (a halted vCPU is woken through the hypervisor: ~0.1 ms here, more than a whole depth-6
// fpt tile takes to generate) on every reply it waited more than a moment for — so curl's times
// for a cold tile include a cost of the client's, not the server's. Polling the socket without
// sleeping removes it; "block" (plain blocking reads, as curl does) shows what it was.
// Plain POSIX sockets: the client must cost as little as possible and not depend on the
// project's libraries.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <strings.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace {

// The value of the Content-Length header in `head` (status line and headers), or -1.
long ContentLength(std::string_view head) {
  size_t line = head.find("\r\n");
  while (line != std::string_view::npos && line + 2 < head.size()) {
    const size_t start = line + 2;
    const size_t end = head.find("\r\n", start);
    const std::string_view field = head.substr(start, end - start);
    constexpr std::string_view kName = "content-length:";
    if (field.size() > kName.size() && strncasecmp(field.data(), kName.data(), kName.size()) == 0) {
      return std::strtol(std::string(field.substr(kName.size())).c_str(), nullptr, 10);
    }
    line = end;
  }
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4 || (std::strcmp(argv[2], "spin") != 0 && std::strcmp(argv[2], "block") != 0)) {
    std::fprintf(stderr, "usage: latency_client PORT spin|block TARGET...\n");
    return 2;
  }
  const int port = std::atoi(argv[1]);
  const bool spin = std::strcmp(argv[2], "spin") == 0;
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  inet_pton(AF_INET, "127.0.0.1", &address.sin_addr);
  if (fd < 0 || connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    std::perror("latency_client: connect");
    return 1;
  }
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  std::vector<char> buffer(size_t{64} << 20);
  for (int i = 3; i < argc; ++i) {
    const std::string request = std::string("GET ") + argv[i] +
                                " HTTP/1.1\r\nHost: 127.0.0.1\r\nUser-Agent: latency\r\n\r\n";
    const auto sent = std::chrono::steady_clock::now();
    if (send(fd, request.data(), request.size(), MSG_NOSIGNAL) !=
        static_cast<ssize_t>(request.size())) {
      std::perror("latency_client: send");
      return 1;
    }
    size_t have = 0, head = 0, total = 0;  // total: head + body, once the head is complete
    while (total == 0 || have < total) {
      const ssize_t n =
          recv(fd, buffer.data() + have, buffer.size() - have, spin ? MSG_DONTWAIT : 0);
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) continue;
      if (n <= 0) {
        std::fprintf(stderr, "latency_client: connection closed during %s\n", argv[i]);
        return 1;
      }
      have += static_cast<size_t>(n);
      if (total == 0) {
        const std::string_view received(buffer.data(), have);
        const size_t end = received.find("\r\n\r\n");
        if (end == std::string_view::npos) continue;
        head = end + 4;
        const long length = ContentLength(received.substr(0, end));
        if (length < 0) {
          std::fprintf(stderr, "latency_client: no Content-Length for %s\n", argv[i]);
          return 1;
        }
        total = head + static_cast<size_t>(length);
        if (total > buffer.size()) {
          std::fprintf(stderr, "latency_client: reply too large\n");
          return 1;
        }
      }
    }
    const double micros =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - sent).count();
    const int status = std::atoi(buffer.data() + 9);  // "HTTP/1.1 200"
    std::printf("%s %.1f %d %zu\n", argv[i], micros, status, total - head);
    if (status != 200) return 1;
    // Pipelining is not used: a reply is complete before the next request, so nothing is left over.
    if (have != total) {
      std::fprintf(stderr, "latency_client: unexpected bytes after the reply\n");
      return 1;
    }
  }
  close(fd);
  return 0;
}
