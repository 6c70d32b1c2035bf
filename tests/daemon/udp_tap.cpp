// udp_tap: records the datagrams arriving on a UDP port into a file, one per line (saloamd's
// JSON-lines stream), until SIGTERM/SIGINT. Runs inside the QEMU guest of test_saloamd_vm,
// where busybox has no UDP listener. Prints "udp_tap ready" once bound.
//   udp_tap PORT FILE

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: udp_tap PORT FILE\n");
    return 2;
  }
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(std::atoi(argv[1])));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const int buffer = 4 << 20;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &buffer, sizeof buffer);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    std::perror("udp_tap: bind");
    return 1;
  }
  std::FILE* out = std::fopen(argv[2], "w");
  if (out == nullptr) {
    std::perror("udp_tap: open");
    return 1;
  }
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  std::printf("udp_tap ready\n");
  std::fflush(stdout);
  char datagram[65536];
  unsigned long count = 0;
  while (!g_stop) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    const ssize_t n = ::recv(fd, datagram, sizeof datagram, 0);
    if (n <= 0) continue;
    std::fwrite(datagram, 1, static_cast<std::size_t>(n), out);
    if (datagram[n - 1] != '\n') std::fputc('\n', out);
    ++count;
  }
  std::fclose(out);
  std::printf("udp_tap: %lu datagrams\n", count);
  return 0;
}
