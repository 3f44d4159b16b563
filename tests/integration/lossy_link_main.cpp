// pbvs_lossy_link: a link between two network namespaces (two "hosts") that loses and
// reorders packets, for the two-host test. The kernel here has no netem (CONFIG_NET_SCH_NETEM
// is not set), so this does its job in user space: a TUN device in each namespace, every IP
// packet read from one written to the other, a fraction --loss dropped and a fraction
// --reorder held back --delay-ms (15 ms) while the rest goes at once, so everything sent in
// between overtakes it (netem's reordering; at 15 ms the next ROBOT_STATUS of a 100 Hz
// stream too). Both kernels' stacks are real: multicast, fragmentation and reassembly
// happen there.
//   pbvs_lossy_link --netns-a /proc/PID/ns/net --netns-b /proc/PID/ns/net
//                   [--loss F] [--reorder F] [--delay-ms D] [--seed N] [--ready FILE]
// Creates tun_a in A and tun_b in B (the caller sets addresses and routes), touches --ready
// when both exist, and on SIGTERM prints the packets forwarded, dropped and reordered.
// A test fixture, not part of pbvs-dekf.

#include <fcntl.h>
#include <linux/if.h>
#include <linux/if_tun.h>
#include <poll.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <csignal>
#include <deque>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "runtime/process.h"

namespace {


int OpenTunIn(const std::string& netns, const char* name) {
  const int ns = open(netns.c_str(), O_RDONLY | O_CLOEXEC);
  if (ns < 0 || setns(ns, CLONE_NEWNET) != 0) {
    std::perror(("setns " + netns).c_str());
    std::exit(1);
  }
  close(ns);
  const int fd = open("/dev/net/tun", O_RDWR | O_CLOEXEC);
  ifreq request{};
  request.ifr_flags = IFF_TUN | IFF_NO_PI;
  std::strncpy(request.ifr_name, name, IFNAMSIZ - 1);
  if (fd < 0 || ioctl(fd, TUNSETIFF, &request) != 0) {
    std::perror("TUNSETIFF");
    std::exit(1);
  }
  return fd;
}

struct Held {
  int64_t release_utime;
  std::vector<uint8_t> packet;
};

struct Direction {
  const char* name;
  int from, to;
  std::deque<Held> held;  // in release order (one delay for all)
  int64_t forwarded = 0, dropped = 0, delayed = 0;
};

void Send(int fd, const std::vector<uint8_t>& packet) {
  if (write(fd, packet.data(), packet.size()) < 0 && errno != EIO) std::perror("write tun");
}

}  // namespace

int main(int argc, char** argv) {
  std::string netns_a, netns_b, ready;
  double loss = 0.0, reorder = 0.0, delay_ms = 15.0;
  uint64_t seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--netns-a") netns_a = value;
    else if (flag == "--netns-b") netns_b = value;
    else if (flag == "--loss") loss = std::stod(value);
    else if (flag == "--reorder") reorder = std::stod(value);
    else if (flag == "--delay-ms") delay_ms = std::stod(value);
    else if (flag == "--seed") seed = std::stoull(value);
    else if (flag == "--ready") ready = value;
    else { std::cerr << "pbvs_lossy_link: unknown flag " << flag << "\n"; return 2; }
  }
  if (netns_a.empty() || netns_b.empty() || loss < 0 || loss > 1 || reorder < 0 || reorder > 1) {
    std::cerr << "usage: pbvs_lossy_link --netns-a NS --netns-b NS [--loss F] [--reorder F]\n";
    return 2;
  }
  pbvs::InstallShutdownHandlers();
  const int a = OpenTunIn(netns_a, "tun_a");
  const int b = OpenTunIn(netns_b, "tun_b");
  if (!ready.empty()) std::ofstream(ready) << "ready\n";
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Direction dirs[2] = {{"A->B", a, b, {}, 0, 0, 0}, {"B->A", b, a, {}, 0, 0, 0}};
  const auto delay_utime = static_cast<int64_t>(delay_ms * 1000.0);
  std::vector<uint8_t> buffer(70000);
  while (!pbvs::ShutdownRequested()) {
    pollfd fds[2] = {{a, POLLIN, 0}, {b, POLLIN, 0}};
    if (poll(fds, 2, 1) < 0 && errno != EINTR) break;
    const int64_t now = pbvs::MonotonicUtime();
    for (int k = 0; k < 2; ++k) {
      Direction& d = dirs[k];
      if (fds[k].revents & POLLIN) {
        const ssize_t n = read(d.from, buffer.data(), buffer.size());
        if (n > 0) {
          std::vector<uint8_t> packet(buffer.begin(), buffer.begin() + n);
          if (uniform(random) < loss) {
            ++d.dropped;
          } else if (uniform(random) < reorder) {
            d.held.push_back({now + delay_utime, std::move(packet)});
            ++d.delayed;
          } else {
            Send(d.to, packet);
            ++d.forwarded;
          }
        }
      }
      while (!d.held.empty() && d.held.front().release_utime <= now) {
        Send(d.to, d.held.front().packet);
        d.held.pop_front();
        ++d.forwarded;
      }
    }
  }
  for (const Direction& d : dirs) {
    std::cout << "pbvs_lossy_link " << d.name << ": forwarded " << d.forwarded << ", dropped "
              << d.dropped << ", delayed (overtaken) " << d.delayed << "\n";
  }
  return 0;
}
