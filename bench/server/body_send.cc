// How a cached tile's body can go from send memory (a memfd mapped shared, server/src/
// send_memory.h) into a loopback TCP socket, and what each way costs the sending thread and the
// receiving one:
//   sendfile  sendfile(2) from the memfd, as planet-server sends bodies when no pipe is free;
//   vmsplice  vmsplice(2) of the mapped pages into a pipe (1 MiB), then splice(2) to the socket;
//   send      send(2) from the mapping (a copy), as planet-server sends smaller bodies;
//   disk-*    the same from a file written to a disk file system (BODY_SEND_DISK_DIR, default
//             /var/tmp), whose page cache holds it as nginx's static files are held;
//   thp-*     vmsplice from anonymous memory in transparent huge pages (madvise).
// The writer runs on CPU 0, a reader draining the socket 8 KiB at a time (as wrk reads) on CPU
// 1; loopback's receive work is done in the sender's system calls, the copy out in the reader's.
// Prints, per body size and way, the writer's and the reader's CPU time per body
// (CLOCK_THREAD_CPUTIME_ID): the medians of the rounds. This VM's rounds differ by up to 2x:
// run it several times on a quiet machine.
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

struct Costs {
  double writer = 0;  // CPU microseconds per body
  double reader = 0;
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

// The writer's and the reader's CPU microseconds per body for `bodies` bodies on a fresh
// connection. The reader reads 8 KiB at a time, as wrk does.
Costs Measure(Way way, const Memory& memory, size_t size, int bodies) {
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
  double reader_micros = 0;
  std::thread reader([&] {
    Pin(1);
    std::vector<char> buffer(8192);
    const double start = ThreadCpuSeconds();
    for (size_t total = 0, want = size * static_cast<size_t>(bodies); total < want;) {
      const ssize_t n = read(client, buffer.data(), buffer.size());
      if (n <= 0) Die("read");
      total += static_cast<size_t>(n);
    }
    reader_micros = (ThreadCpuSeconds() - start) * 1e6 / bodies;
  });
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) Die("pipe");
  fcntl(pipe_fds[1], F_SETPIPE_SZ, 1 << 20);  // at most /proc/sys/fs/pipe-max-size
  const double start = ThreadCpuSeconds();
  for (int i = 0; i < bodies; ++i) SendBody(way, memory, size, server, pipe_fds);
  const double micros = (ThreadCpuSeconds() - start) * 1e6 / bodies;
  reader.join();
  for (int fd : {pipe_fds[0], pipe_fds[1], server, client, listener}) close(fd);
  return {micros, reader_micros};
}

// The bytes every way sends.
void Fill(char* bytes, size_t size) {
  for (size_t i = 0; i < size; ++i) bytes[i] = static_cast<char>(i * 7);
}

// Send memory as planet-server has it: a memfd mapped shared.
Memory MemfdMemory(size_t capacity) {
  Memory memory;
  memory.fd = memfd_create("body_send", 0);
  if (memory.fd < 0 || ftruncate(memory.fd, static_cast<off_t>(capacity)) != 0) Die("memfd");
  memory.bytes =
      static_cast<char*>(mmap(nullptr, capacity, PROT_READ | PROT_WRITE, MAP_SHARED, memory.fd, 0));
  if (memory.bytes == MAP_FAILED) Die("mmap");
  Fill(memory.bytes, capacity);
  return memory;
}

// A file written into a disk file system's page cache (as nginx's static files are), unlinked.
Memory DiskMemory(size_t capacity, const char* directory) {
  Memory memory;
  memory.fd = open(directory, O_TMPFILE | O_RDWR, 0600);
  if (memory.fd < 0) Die("O_TMPFILE");
  std::vector<char> bytes(capacity);
  Fill(bytes.data(), capacity);
  if (write(memory.fd, bytes.data(), capacity) != static_cast<ssize_t>(capacity)) Die("write");
  memory.bytes = static_cast<char*>(mmap(nullptr, capacity, PROT_READ, MAP_SHARED, memory.fd, 0));
  if (memory.bytes == MAP_FAILED) Die("mmap");
  return memory;
}

// Anonymous memory in transparent huge pages where the machine allows them (`madvise`).
Memory AnonymousHugeMemory(size_t capacity) {
  constexpr size_t kHuge = size_t{2} << 20;
  const size_t bytes = (capacity + kHuge - 1) / kHuge * kHuge;
  void* p =
      mmap(nullptr, bytes + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) Die("mmap");
  auto* aligned =
      reinterpret_cast<char*>((reinterpret_cast<uintptr_t>(p) + kHuge - 1) / kHuge * kHuge);
  madvise(aligned, bytes, MADV_HUGEPAGE);
  Memory memory;
  memory.bytes = aligned;
  Fill(memory.bytes, capacity);
  return memory;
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
  const char* disk_directory = std::getenv("BODY_SEND_DISK_DIR");
  const Memory memfd = MemfdMemory(capacity);
  const Memory disk = DiskMemory(capacity, disk_directory ? disk_directory : "/var/tmp");
  const Memory huge = AnonymousHugeMemory(capacity);
  struct Column {
    const char* name;
    Way way;
    const Memory* memory;
  };
  const Column columns[] = {
      {"sendfile", Way::kSendfile, &memfd},
      {"vmsplice", Way::kVmsplice, &memfd},
      {"send", Way::kSend, &memfd},
      {"disk-sendfile", Way::kSendfile, &disk},
      {"disk-vmsplice", Way::kVmsplice, &disk},
      {"thp-vmsplice", Way::kVmsplice, &huge},
  };
  Pin(0);
  std::printf("CPU us per body, writer / reader (8 KiB reads), median of %d rounds of %d bodies\n",
              rounds, bodies);
  std::printf("%9s", "bytes");
  for (const Column& c : columns) std::printf(" %15s", c.name);
  std::printf("\n");
  for (size_t size : sizes) {
    std::printf("%9zu", size);
    for (const Column& c : columns) {
      std::vector<double> writer, reader;
      for (int r = 0; r < rounds; ++r) {
        const Costs costs = Measure(c.way, *c.memory, size, bodies);
        writer.push_back(costs.writer);
        reader.push_back(costs.reader);
      }
      std::sort(writer.begin(), writer.end());
      std::sort(reader.begin(), reader.end());
      std::printf(" %7.1f / %5.1f", writer[writer.size() / 2], reader[reader.size() / 2]);
    }
    std::printf("\n");
  }
}
