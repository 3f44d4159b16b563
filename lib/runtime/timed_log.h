#pragma once
// Every line a process logs carries its time, so a transition (the controller's EXCITE ->
// SERVO) can be placed in the run without decoding the bus:
//   [t+  12.345 08:47:28.123] pbvs_controller: EXCITE -> SERVO (...)
// t is the bus time (the CLOCK_REALTIME utime the bus stamps with) in s since the run's start
// (PBVS_RUN_START_UTIME, which sim/launch.sh exports; a process started by hand counts from
// its own start), then the local wall time to the ms. RunProcess installs it on std::cerr;
// pbvs_timestamp gives the same prefix to the lines of a program that is not ours (lcm-logger,
// a hardware driver) in the launcher.

#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <streambuf>
#include <string>

namespace pbvs {

// The environment variable with the run's start, in utime.
inline constexpr const char* kRunStartEnv = "PBVS_RUN_START_UTIME";

// "[t+  12.345 08:47:28.123] " for a line begun at now_utime in a run started at start_utime.
std::string LogLinePrefix(int64_t now_utime, int64_t start_utime);

// Whether `line` already begins with a LogLinePrefix.
bool IsTimedLine(const std::string& line);

// The run's start from `text` (the variable's value): a utime > 0 written as digits only;
// nullopt for anything else (unset, empty, garbage, a negative or overflowing number).
std::optional<int64_t> ParseRunStart(const char* text);

// A streambuf that writes LogLinePrefix before the first character of every line and passes
// everything on to `sink`. Locked, so lines written from several threads keep their prefix.
class TimedLineBuffer : public std::streambuf {
 public:
  using Clock = std::function<int64_t()>;
  TimedLineBuffer(std::streambuf* sink, int64_t start_utime, Clock now_utime);

 protected:
  int overflow(int c) override;
  std::streamsize xsputn(const char* text, std::streamsize count) override;
  int sync() override;

 private:
  bool PutLocked(char c);

  std::streambuf* sink_;
  int64_t start_utime_;
  Clock now_utime_;
  bool at_line_start_ = true;
  std::mutex mutex_;
};

// The run's start: $PBVS_RUN_START_UTIME if it holds one (ParseRunStart), else now.
int64_t RunStartUtime();

// Puts a TimedLineBuffer in front of std::cerr for the rest of the process (once; later calls
// do nothing), timed from $PBVS_RUN_START_UTIME or else from now.
void InstallTimedLog();

}  // namespace pbvs
