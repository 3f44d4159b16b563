#pragma once
// The launcher's watchdog (app/watchdog_main.cpp): a process that is alive but has stopped
// producing (stalled on a poisoned input, deadlocked, starved) is a fault as much as one that
// died. Each watched process has one output channel it publishes steadily; the channel is
// silent too long once no authentic message came for
//   timeout = max(min_timeout_s, periods x the median interval measured on that channel),
// so the timeout follows the rates the run actually has (a 100 Hz ROBOT_STATUS and a 30 Hz
// TARGET_POSE get the same floor, a slow channel more). A channel never heard within
// startup_s of the start is a fault too. No clock and no LCM: the caller passes the time.

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace pbvs {

struct WatchedOutput {
  std::string process;  // e.g. "estimator"
  std::string channel;  // e.g. "TARGET_POSE"
};

struct OutputWatchdogOptions {
  // s; longer than any stall the loop rides through by design (SIGSTOP of 1 s, the 1.5 s
  // stream takeover of bus.yaml), shorter than an operator would wait.
  double min_timeout_s = 2.0;
  double periods = 20.0;   // timeout in measured intervals, > 1
  double startup_s = 15.0; // s for every channel's first message (a cold start builds caches)
  // Throws std::invalid_argument naming the field.
  void Validate() const;
};

class OutputWatchdog {
 public:
  // Throws std::invalid_argument for invalid options, no outputs, or a channel watched twice.
  OutputWatchdog(std::vector<WatchedOutput> outputs, OutputWatchdogOptions options,
                 int64_t start_utime);

  // An authentic message on a channel (others are ignored).
  void OnMessage(const std::string& channel, int64_t now_utime);

  // The first fault at now_utime, naming the process, its channel, the silence and the
  // timeout; nullopt while every output is live.
  std::optional<std::string> Check(int64_t now_utime) const;

  // One line per output: rate measured and timeout in force.
  std::string Describe(int64_t now_utime) const;

  // us; the timeout in force for output i.
  int64_t TimeoutUtime(std::size_t i) const;

 private:
  struct State {
    WatchedOutput output;
    int64_t last_utime = 0;  // 0: never heard
    int64_t count = 0;
    std::deque<int64_t> intervals;  // us, the latest kWindow
  };
  static constexpr std::size_t kWindow = 64;
  int64_t MedianInterval(const State& state) const;

  OutputWatchdogOptions options_;
  int64_t start_utime_;
  std::vector<State> states_;
};

}  // namespace pbvs
