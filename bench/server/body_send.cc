// How a cached tile's body can go from send memory (a memfd mapped shared, server/src/
// send_memory.h) into a loopback TCP socket, and what each way costs the sending thread:
//   sendfile  sendfile(2) from the memfd, as planet-server sends bodies from 32 KiB;
//   vmsplice  vmsplice(2) of the mapped pages into a pipe (1 MiB), then splice(2) to the socket;
//   send      send(2) from the mapping (a copy), as planet-server sends smaller bodies.
// The writer runs on CPU 0, a reader draining the socket on CPU 1 (loopback's receive work is
// done in the sender's system calls, so it is in every figure alike). Prints, per body size and
// way, the writer's CPU time per body (CLOCK_THREAD_CPUTIME_ID): the median of the rounds.
//
//   c++ -std=c++20 -O2 -pthread bench/server/body_send.cc -o /tmp/body_send && /tmp/body_send
//   /tmp/body_send ROUNDS BODIES SIZE...   (defaults: 5 rounds of 2,000 bodies, the four tiles
//                                           of bench/server/cached.sh)
#include <fcntl.h>
#include <netinet/in.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/sendfile.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <thread>
#include <vector>

namespace {

[[noreturn]] void Die(const char* what) {
  std::fprintf(stderr, "body_send: %s: %s\n", what, std::strerror(errno));
  std::exit(1);
}

void Pin(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (sched_setaffinity(0, sizeof set, &set) != 0) Die("sched_setaffinity");
}

double ThreadCpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

enum class Way { kSendfile, kVmsplice, kSend };

struct Memory {
  int fd = -1;
  char* bytes = nullptr;
};

// One body of `size` bytes from `memory` into `socket` (blocking), the chosen way.
void SendBody(Way way, const Memory& memory, size_t size, int socket, const int pipe[2]) {
  size_t left = size;
  if (way == Way::kSendfile) {
    off_t offset = 0;
    while (left > 0) {
      const ssize_t n = sendfile(socket, memory.fd, &offset, left);
      if (n <= 0) Die("sendfile");
      left -= static_cast<size_t>(n);
    }
  } else if (way == Way::kVmsplice) {
    char* at = memory.bytes;
    while (left > 0) {
      iovec iov{at, left};
      const ssize_t n = vmsplice(pipe[1], &iov, 1, 0);
      if (n <= 0) Die("vmsplice");
      at += n;
      left -= static_cast<size_t>(n);
      for (size_t in_pipe = static_cast<size_t>(n); in_pipe > 0;) {
        const ssize_t k =
            splice(pipe[0], nullptr, socket, nullptr, in_pipe, left > 0 ? SPLICE_F_MORE : 0);
        if (k <= 0) Die("splice");
        in_pipe -= static_cast<size_t>(k);
      }
    }
  } else {
    const char* at = memory.bytes;
    while (left > 0) {
      const ssize_t n = send(socket, at, left, MSG_NOSIGNAL);
      if (n <= 0) Die("send");
      at += n;
      left -= static_cast<size_t>(n);
    }
  }
}

// The writer's CPU microseconds per body for `bodies` bodies on a fresh connection.
double Measure(Way way, const Memory& memory, size_t size, int bodies) {
  const int listener = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  if (bind(listener, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      listen(listener, 1) != 0 ||
      getsockname(listener, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    Die("listen");
  }
  const int client = socket(AF_INET, SOCK_STREAM, 0);
  if (connect(client, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) Die("connect");
  const int server = accept(listener, nullptr, nullptr);
  if (server < 0) Die("accept");
  std::thread reader([&] {
    Pin(1);
    std::vector<char> buffer(65536);
    for (size_t total = 0, want = size * static_cast<size_t>(bodies); total < want;) {
      const ssize_t n = read(client, buffer.data(), buffer.size());
      if (n <= 0) Die("read");
      total += static_cast<size_t>(n);
    }
  });
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) Die("pipe");
  fcntl(pipe_fds[1], F_SETPIPE_SZ, 1 << 20);  // at most /proc/sys/fs/pipe-max-size
  const double start = ThreadCpuSeconds();
  for (int i = 0; i < bodies; ++i) SendBody(way, memory, size, server, pipe_fds);
  const double micros = (ThreadCpuSeconds() - start) * 1e6 / bodies;
  reader.join();
  for (int fd : {pipe_fds[0], pipe_fds[1], server, client, listener}) close(fd);
  return micros;
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 5;
  const int bodies = argc > 2 ? std::atoi(argv[2]) : 2000;
  std::vector<size_t> sizes;
  for (int i = 3; i < argc; ++i) sizes.push_back(std::strtoull(argv[i], nullptr, 10));
  if (sizes.empty()) sizes = {4145, 22792, 54425, 319768};  // fpt 6, glb 6, fpt 8, glb 8
  if (rounds < 1 || bodies < 1) {
    std::fprintf(stderr, "usage: body_send [ROUNDS [BODIES [SIZE...]]]\n");
    return 2;
  }
  const size_t capacity = *std::max_element(sizes.begin(), sizes.end());
  Memory memory;
  memory.fd = memfd_create("body_send", 0);
  if (memory.fd < 0 || ftruncate(memory.fd, static_cast<off_t>(capacity)) != 0) Die("memfd");
  memory.bytes =
      static_cast<char*>(mmap(nullptr, capacity, PROT_READ | PROT_WRITE, MAP_SHARED, memory.fd, 0));
  if (memory.bytes == MAP_FAILED) Die("mmap");
  for (size_t i = 0; i < capacity; ++i) memory.bytes[i] = static_cast<char>(i * 7);
  Pin(0);
  std::printf("writer CPU us per body, median of %d rounds of %d bodies\n", rounds, bodies);
  std::printf("%9s %10s %10s %10s\n", "bytes", "sendfile", "vmsplice", "send");
  for (size_t size : sizes) {
    std::printf("%9zu", size);
    for (Way way : {Way::kSendfile, Way::kVmsplice, Way::kSend}) {
      std::vector<double> runs;
      for (int r = 0; r < rounds; ++r) runs.push_back(Measure(way, memory, size, bodies));
      std::sort(runs.begin(), runs.end());
      std::printf(" %10.1f", runs[runs.size() / 2]);
    }
    std::printf("\n");
  }
}
