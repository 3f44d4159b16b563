// pbvs_arm_emulator: the simulated arm's controller behind a real link, speaking the arm
// driver template's protocol (lib/robot_driver/arm_protocol.h) on TCP or a pseudo-terminal,
// so pbvs_arm_driver is run and checked (pbvs_driver_check) through its real transport.
// Behaviour in sim/robot/arm_emulator.h; this file owns the sockets and the clock.

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "sim/robot/arm_emulator.h"
#include "sim/robot/robot_sim_config.h"
#include "robot_driver/arm_transport.h"
#include "runtime/process.h"

namespace {

constexpr const char* kName = "pbvs_arm_emulator";

constexpr const char* kUsage = R"(usage: pbvs_arm_emulator (--listen tcp:HOST:PORT | --pty LINK) [options]

The simulated arm's controller (the robot sim's servo and encoders) behind a real link,
answering READ / MOVE / STOP (lib/robot_driver/arm_protocol.h): the counterpart of
pbvs_arm_driver for tests and for trying a driver before the arm. Serves one driver at a
time. Stops with SIGINT / SIGTERM.

options:
  --listen tcp:HOST:PORT  accept a driver on this TCP address
  --pty LINK              create a pseudo-terminal and link its device at LINK (a serial
                          port: pbvs_arm_driver --arm serial:LINK)
  --config FILE           robot sim config: servo, limits, encoders (default: config/robot_sim.yaml)
  --help                  this text
)";

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

int Listen(const std::string& spec) {
  const std::string address = spec.substr(4);
  const std::size_t colon = address.rfind(':');
  if (spec.rfind("tcp:", 0) != 0 || colon == std::string::npos) {
    throw pbvs::CommandLineError("--listen: expected tcp:HOST:PORT, received '" + spec + "'");
  }
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (getaddrinfo(address.substr(0, colon).c_str(), address.substr(colon + 1).c_str(), &hints,
                  &found) != 0 || found == nullptr) {
    throw std::runtime_error("--listen: cannot resolve '" + address + "'");
  }
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  const bool ok = fd >= 0 && bind(fd, found->ai_addr, found->ai_addrlen) == 0 && listen(fd, 1) == 0;
  freeaddrinfo(found);
  if (!ok) throw std::runtime_error(Errno("--listen " + address));
  return fd;
}

// The master side of a new pseudo-terminal, its device linked at `link`. The emulator keeps
// the device open itself, so the master never hangs up between two drivers.
int OpenPty(const std::string& link, int* keep_open) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) {
    throw std::runtime_error(Errno("posix_openpt"));
  }
  const std::string device = ptsname(master);
  *keep_open = open(device.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (*keep_open < 0) throw std::runtime_error(Errno("open " + device));
  pbvs::MakeRawTty(*keep_open, 115200, device);
  unlink(link.c_str());
  if (symlink(device.c_str(), link.c_str()) != 0) throw std::runtime_error(Errno("symlink " + link));
  return master;
}

int Run(const pbvs::CommandLine& cli, const std::string& config_path) {
  const pbvs::RobotSimConfig config = pbvs::LoadRobotSimConfig(config_path);
  pbvs::ArmEmulator arm(config.options);
  const bool tcp = cli.Has("listen");
  if (tcp == cli.Has("pty")) {
    throw pbvs::CommandLineError("expected one of --listen tcp:HOST:PORT or --pty LINK, received " +
                                 std::string(tcp ? "both" : "neither"));
  }
  int listener = -1, keep_open = -1;
  std::unique_ptr<pbvs::FdLineTransport> client;
  if (tcp) {
    listener = Listen(cli.Get("listen", ""));
    std::cerr << kName << ": listening on " << cli.Get("listen", "") << std::endl;
  } else {
    const std::string link = cli.Get("pty", "");
    client = std::make_unique<pbvs::FdLineTransport>(OpenPty(link, &keep_open), "pty " + link);
    std::cerr << kName << ": serving the pseudo-terminal " << link << std::endl;
  }
  int64_t last = pbvs::MonotonicUtime();
  while (!pbvs::ShutdownRequested()) {
    if (!client) {
      pollfd p{listener, POLLIN, 0};
      if (poll(&p, 1, 1) > 0) {
        const int fd = accept4(listener, nullptr, nullptr, SOCK_CLOEXEC);
        if (fd >= 0) {
          client = std::make_unique<pbvs::FdLineTransport>(fd, "tcp client");
          std::cerr << kName << ": a driver connected" << std::endl;
        }
      }
    } else {
      try {
        if (auto line = client->ReadLine(1)) {
          // The servo brought up to now first: the reply reads the encoders as they are.
          const int64_t now = pbvs::MonotonicUtime();
          arm.Advance(1e-6 * static_cast<double>(now - last));
          last = now;
          client->WriteLine(arm.Handle(*line, pbvs::NowUtime()));
        }
      } catch (const std::runtime_error& e) {
        std::cerr << kName << ": " << e.what() << "; waiting for the next driver" << std::endl;
        if (tcp) client.reset();
      }
    }
    const int64_t now = pbvs::MonotonicUtime();
    arm.Advance(1e-6 * static_cast<double>(now - last));  // whole servo ticks, rest carried
    last = now;
  }
  std::cerr << kName << ": stopping; " << arm.requests() << " requests, " << arm.errors()
            << " refused" << std::endl;
  if (keep_open >= 0) close(keep_open);
  if (listener >= 0) close(listener);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pbvs::RunProcess(
      {kName, kUsage, {"listen", "pty"}, {}, "robot_sim.yaml"}, argc, argv, Run);
}
