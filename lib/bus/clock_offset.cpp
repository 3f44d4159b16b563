#include "bus/clock_offset.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace pbvs {

void ClockOffsetOptions::Validate() const {
  if (!(std::isfinite(warn_offset_s) && warn_offset_s > 0.0)) {
    throw std::invalid_argument("ClockOffsetOptions.warn_offset_s: expected a time > 0 s, received " +
                                std::to_string(warn_offset_s));
  }
  if (window < 1) {
    throw std::invalid_argument("ClockOffsetOptions.window: expected a count >= 1, received " +
                                std::to_string(window));
  }
}

ClockOffsetMonitor::ClockOffsetMonitor(const ClockOffsetOptions& options) : options_(options) {
  options_.Validate();
}

void ClockOffsetMonitor::Add(const std::string& source, int64_t sent_utime, int64_t receipt_utime) {
  if (sent_utime <= 0) return;
  Source& s = sources_[source];
  s.delays.push_back(receipt_utime - sent_utime);
  while (static_cast<int>(s.delays.size()) > options_.window) s.delays.pop_front();
}

int64_t ClockOffsetMonitor::MinimumOf(const Source& s) {
  return *std::min_element(s.delays.begin(), s.delays.end());
}

std::vector<ClockOffset> ClockOffsetMonitor::Offsets() const {
  std::vector<ClockOffset> out;
  for (const auto& [source, s] : sources_) {
    // receipt - sent = delay - offset, so the offset is minus the smallest of them.
    out.push_back({source, -1e-6 * static_cast<double>(MinimumOf(s)),
                   static_cast<int>(s.delays.size())});
  }
  return out;
}

std::vector<std::string> ClockOffsetMonitor::TakeWarnings() {
  std::vector<std::string> lines;
  for (auto& [source, s] : sources_) {
    if (static_cast<int>(s.delays.size()) < options_.window) continue;
    const double offset = -1e-6 * static_cast<double>(MinimumOf(s));
    const bool beyond = std::abs(offset) > options_.warn_offset_s;
    if (beyond && !s.warned) {
      std::ostringstream line;
      line << std::fixed << std::setprecision(1) << "the clock of '" << source << "' is "
           << std::abs(offset) * 1e3 << " ms " << (offset > 0 ? "ahead of" : "behind")
           << " this host's (the smallest of " << s.delays.size()
           << " receipt - send delays of its PBVS_HEALTH): its stamps are compared with this "
              "host's unconverted, so sync the hosts' clocks (chrony or PTP; docs/hardware.md "
              "\"Several hosts\"); more than "
           << options_.warn_offset_s * 1e3 << " ms is warned";
      lines.push_back(line.str());
    }
    s.warned = beyond;
  }
  return lines;
}

}  // namespace pbvs
