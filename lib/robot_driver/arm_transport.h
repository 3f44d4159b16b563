#pragma once
// The byte link between a driver and its arm's controller, apart from what the bytes mean
// (robot_driver/arm_protocol.h): lines of text over TCP or a serial port. A real arm with
// another link (CAN, EtherCAT through a vendor library) implements ArmTransport or replaces
// the driver's I/O altogether; see docs/hardware.md "A robot driver".

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

namespace pbvs {

class ArmTransport {
 public:
  virtual ~ArmTransport() = default;
  // Sends one line ('\n' appended). Throws std::runtime_error when the link is down.
  virtual void WriteLine(const std::string& line) = 0;
  // The next line without its '\n' (a '\r' before it is dropped), or nullopt if none came
  // within timeout_ms. Throws std::runtime_error when the link is down, or when a line runs
  // past max_line_bytes (the arm's side is input too: nothing unbounded is buffered).
  virtual std::optional<std::string> ReadLine(int timeout_ms) = 0;
  // "tcp 127.0.0.1:7700", "serial /dev/ttyUSB0 at 115200 baud".
  virtual std::string Describe() const = 0;
};

inline constexpr std::size_t kMaxArmLineBytes = 1024;

// A line transport over a connected file descriptor (a socket or a tty), which it owns.
class FdLineTransport : public ArmTransport {
 public:
  FdLineTransport(int fd, std::string description);
  ~FdLineTransport() override;
  FdLineTransport(const FdLineTransport&) = delete;
  FdLineTransport& operator=(const FdLineTransport&) = delete;

  void WriteLine(const std::string& line) override;
  std::optional<std::string> ReadLine(int timeout_ms) override;
  std::string Describe() const override { return description_; }
  int fd() const { return fd_; }

 private:
  // The first complete line in buffer_, removed from it.
  std::optional<std::string> TakeLine();

  int fd_ = -1;
  std::string description_;
  std::string buffer_;
};

// Opens "tcp:HOST:PORT" (connects) or "serial:DEVICE[:BAUD]" (raw 8N1, default 115200).
// Throws std::invalid_argument for a malformed spec ("expected ..., received ...") and
// std::runtime_error when the connection or the device cannot be opened, naming why.
std::unique_ptr<ArmTransport> OpenArmTransport(const std::string& spec);

// The speed_t of a standard baud rate (9600 .. 921600), or throws std::invalid_argument.
unsigned BaudConstant(int baud);
// Puts a tty into raw 8N1 at baud. Throws std::runtime_error naming the failing call.
void MakeRawTty(int fd, int baud, const std::string& name);

}  // namespace pbvs
