#include "robot_driver/arm_transport.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>
#include <netinet/in.h>
#include <netinet/tcp.h>

namespace pbvs {
namespace {

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

std::unique_ptr<ArmTransport> OpenTcp(const std::string& spec, const std::string& address) {
  const std::size_t colon = address.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == address.size()) {
    throw std::invalid_argument("arm transport: expected tcp:HOST:PORT, received '" + spec + "'");
  }
  const std::string host = address.substr(0, colon);
  const std::string port = address.substr(colon + 1);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const int error = getaddrinfo(host.c_str(), port.c_str(), &hints, &found);
  if (error != 0) {
    throw std::runtime_error("arm transport " + spec + ": cannot resolve '" + host + ":" + port +
                             "': " + gai_strerror(error));
  }
  std::string why = "no address";
  for (addrinfo* a = found; a != nullptr; a = a->ai_next) {
    const int fd = socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) {
      why = Errno("socket");
      continue;
    }
    if (connect(fd, a->ai_addr, a->ai_addrlen) == 0) {
      freeaddrinfo(found);
      const int one = 1;  // lines are small and latency matters: no Nagle delay
      setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
      return std::make_unique<FdLineTransport>(fd, "tcp " + host + ":" + port);
    }
    why = Errno("connect");
    close(fd);
  }
  freeaddrinfo(found);
  throw std::runtime_error("arm transport " + spec + ": cannot connect (" + why +
                           "); is the arm's controller listening?");
}

std::unique_ptr<ArmTransport> OpenSerial(const std::string& spec, const std::string& rest) {
  std::string device = rest;
  int baud = 115200;
  const std::size_t colon = rest.rfind(':');
  if (colon != std::string::npos) {
    device = rest.substr(0, colon);
    const std::string text = rest.substr(colon + 1);
    char* end = nullptr;
    const long value = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || value <= 0 || value > 4000000) {
      throw std::invalid_argument("arm transport: expected serial:DEVICE[:BAUD] with a baud rate, "
                                  "received '" + spec + "'");
    }
    baud = static_cast<int>(value);
  }
  if (device.empty()) {
    throw std::invalid_argument("arm transport: expected serial:DEVICE[:BAUD], received '" + spec +
                                "'");
  }
  BaudConstant(baud);  // refuse an odd rate before opening anything
  const int fd = open(device.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) {
    throw std::runtime_error("arm transport " + spec + ": " + Errno("cannot open '" + device + "'") +
                             " (permissions: is the user in group dialout?)");
  }
  try {
    MakeRawTty(fd, baud, device);
  } catch (...) {
    close(fd);
    throw;
  }
  return std::make_unique<FdLineTransport>(fd, "serial " + device + " at " + std::to_string(baud) +
                                                   " baud");
}

}  // namespace

unsigned BaudConstant(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default:
      throw std::invalid_argument("serial baud rate: expected one of 9600, 19200, 38400, 57600, "
                                  "115200, 230400, 460800, 921600, received " +
                                  std::to_string(baud));
  }
}

void MakeRawTty(int fd, int baud, const std::string& name) {
  termios tty{};
  if (tcgetattr(fd, &tty) != 0) throw std::runtime_error(Errno("tcgetattr '" + name + "'"));
  cfmakeraw(&tty);
  tty.c_cflag |= CLOCAL | CREAD;
  tty.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS);
  const auto speed = static_cast<speed_t>(BaudConstant(baud));
  if (cfsetispeed(&tty, speed) != 0 || cfsetospeed(&tty, speed) != 0 ||
      tcsetattr(fd, TCSANOW, &tty) != 0) {
    throw std::runtime_error(Errno("setting '" + name + "' to raw 8N1 at " + std::to_string(baud)));
  }
  tcflush(fd, TCIOFLUSH);  // nothing from before the driver started
}

FdLineTransport::FdLineTransport(int fd, std::string description)
    : fd_(fd), description_(std::move(description)) {}

FdLineTransport::~FdLineTransport() {
  if (fd_ >= 0) close(fd_);
}

void FdLineTransport::WriteLine(const std::string& line) {
  const std::string out = line + "\n";
  std::size_t sent = 0;
  while (sent < out.size()) {
    // send with MSG_NOSIGNAL on a socket: a closed peer is an error here, not a SIGPIPE
    // that kills the driver; a tty takes write.
    ssize_t n = send(fd_, out.data() + sent, out.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == ENOTSOCK) n = write(fd_, out.data() + sent, out.size() - sent);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(description_ + ": " + Errno("write"));
    sent += static_cast<std::size_t>(n);
  }
}

std::optional<std::string> FdLineTransport::TakeLine() {
  const std::size_t end = buffer_.find('\n');
  if (end == std::string::npos) {
    if (buffer_.size() > kMaxArmLineBytes) {
      buffer_.clear();
      throw std::runtime_error(description_ + ": a line longer than " +
                               std::to_string(kMaxArmLineBytes) +
                               " bytes from the arm (not this protocol?)");
    }
    return std::nullopt;
  }
  std::string line = buffer_.substr(0, end);
  buffer_.erase(0, end + 1);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

std::optional<std::string> FdLineTransport::ReadLine(int timeout_ms) {
  if (auto line = TakeLine()) return line;
  pollfd p{fd_, POLLIN, 0};
  for (;;) {
    const int ready = poll(&p, 1, timeout_ms);
    if (ready < 0 && errno == EINTR) return std::nullopt;  // a signal: let the caller look
    if (ready < 0) throw std::runtime_error(description_ + ": " + Errno("poll"));
    if (ready == 0) return std::nullopt;
    char chunk[512];
    const ssize_t n = read(fd_, chunk, sizeof(chunk));
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (n < 0) throw std::runtime_error(description_ + ": " + Errno("read"));
    if (n == 0) throw std::runtime_error(description_ + ": the arm closed the link");
    buffer_.append(chunk, static_cast<std::size_t>(n));
    if (auto line = TakeLine()) return line;
  }
}

std::unique_ptr<ArmTransport> OpenArmTransport(const std::string& spec) {
  if (spec.rfind("tcp:", 0) == 0) return OpenTcp(spec, spec.substr(4));
  if (spec.rfind("serial:", 0) == 0) return OpenSerial(spec, spec.substr(7));
  throw std::invalid_argument("arm transport: expected tcp:HOST:PORT or serial:DEVICE[:BAUD], "
                              "received '" + spec + "'");
}

}  // namespace pbvs
