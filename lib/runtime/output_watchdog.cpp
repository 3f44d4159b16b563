#include "runtime/output_watchdog.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace pbvs {
namespace {

int64_t Utime(double seconds) { return static_cast<int64_t>(std::llround(seconds * 1e6)); }

std::string Seconds(int64_t utime, int precision = 1) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << 1e-6 * static_cast<double>(utime) << " s";
  return out.str();
}

void Require(bool ok, const std::string& field, const std::string& expected, double received) {
  if (!ok) {
    std::ostringstream out;
    out << "OutputWatchdogOptions." << field << ": expected " << expected << ", received "
        << received;
    throw std::invalid_argument(out.str());
  }
}

}  // namespace

void OutputWatchdogOptions::Validate() const {
  Require(std::isfinite(min_timeout_s) && min_timeout_s > 0.0, "min_timeout_s", "> 0 s",
          min_timeout_s);
  Require(std::isfinite(periods) && periods > 1.0, "periods", "> 1", periods);
  Require(std::isfinite(startup_s) && startup_s > 0.0, "startup_s", "> 0 s", startup_s);
}

OutputWatchdog::OutputWatchdog(std::vector<WatchedOutput> outputs, OutputWatchdogOptions options,
                               int64_t start_utime)
    : options_(options), start_utime_(start_utime) {
  options_.Validate();
  if (outputs.empty()) {
    throw std::invalid_argument("OutputWatchdog: expected at least one output, received none");
  }
  for (WatchedOutput& output : outputs) {
    for (const State& s : states_) {
      if (s.output.channel == output.channel) {
        throw std::invalid_argument("OutputWatchdog: expected each channel once, received " +
                                    output.channel + " for both " + s.output.process + " and " +
                                    output.process);
      }
    }
    states_.push_back({std::move(output), 0, 0, {}});
  }
}

void OutputWatchdog::OnMessage(const std::string& channel, int64_t now_utime) {
  for (State& s : states_) {
    if (s.output.channel != channel) continue;
    if (s.last_utime != 0 && now_utime > s.last_utime) {
      s.intervals.push_back(now_utime - s.last_utime);
      if (s.intervals.size() > kWindow) s.intervals.pop_front();
    }
    s.last_utime = std::max(s.last_utime, now_utime);
    ++s.count;
    return;
  }
}

int64_t OutputWatchdog::MedianInterval(const State& state) const {
  if (state.intervals.empty()) return 0;
  std::vector<int64_t> sorted(state.intervals.begin(), state.intervals.end());
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  return sorted[sorted.size() / 2];
}

int64_t OutputWatchdog::TimeoutUtime(std::size_t i) const {
  const int64_t median = MedianInterval(states_.at(i));
  return std::max(Utime(options_.min_timeout_s),
                  static_cast<int64_t>(options_.periods * static_cast<double>(median)));
}

std::optional<std::string> OutputWatchdog::Check(int64_t now_utime) const {
  // The output silent the longest is named first: a camera that stops silences the tracker
  // and the estimator after it, and the camera is the cause.
  std::optional<std::string> fault;
  int64_t longest = -1;
  for (std::size_t i = 0; i < states_.size(); ++i) {
    const State& s = states_[i];
    if (s.last_utime == 0) {
      const int64_t waited = now_utime - start_utime_;
      if (waited > Utime(options_.startup_s) && waited > longest) {
        longest = waited;
        fault = s.output.process + " never produced " + s.output.channel + " in " +
                Seconds(waited) + " (expected its first message within " +
                Seconds(Utime(options_.startup_s)) + ")";
      }
      continue;
    }
    const int64_t silent = now_utime - s.last_utime;
    const int64_t timeout = TimeoutUtime(i);
    if (silent > timeout && silent > longest) {
      longest = silent;
      std::ostringstream out;
      out << s.output.process << " stopped producing " << s.output.channel << ": silent for "
          << Seconds(silent) << " after " << s.count << " messages (timeout " << Seconds(timeout)
          << " = max(" << Seconds(Utime(options_.min_timeout_s)) << ", " << options_.periods
          << " x the " << Seconds(MedianInterval(s), 3) << " median interval measured))";
      fault = out.str();
    }
  }
  return fault;
}

std::string OutputWatchdog::Describe(int64_t now_utime) const {
  std::ostringstream out;
  for (std::size_t i = 0; i < states_.size(); ++i) {
    const State& s = states_[i];
    const int64_t median = MedianInterval(s);
    out << (i == 0 ? "" : "; ") << s.output.process << " " << s.output.channel << " "
        << s.count << " messages";
    if (median > 0) {
      out << ", " << std::fixed << std::setprecision(1) << 1e6 / static_cast<double>(median)
          << " Hz, timeout " << Seconds(TimeoutUtime(i));
    } else if (s.last_utime == 0) {
      out << " (none yet, " << Seconds(now_utime - start_utime_) << " since the start)";
    }
  }
  return out.str();
}

}  // namespace pbvs
