#include "runtime/rate_limited_log.h"

#include <stdexcept>
#include <utility>

namespace pbvs {

RateLimitedLog::RateLimitedLog(Sink sink, int64_t interval_utime)
    : sink_(std::move(sink)), interval_utime_(interval_utime) {
  if (interval_utime < 0) {
    throw std::invalid_argument("RateLimitedLog: expected an interval >= 0 us, received " +
                                std::to_string(interval_utime));
  }
}

bool RateLimitedLog::Log(const std::string& key, const std::string& line, int64_t now_utime) {
  auto [it, first] = keys_.try_emplace(key);
  KeyState& state = it->second;
  // A clock step backwards (now < last) must not silence a key for the step's length.
  const bool due =
      first || now_utime - state.last_utime >= interval_utime_ || now_utime < state.last_utime;
  if (!due) {
    ++state.suppressed;
    return false;
  }
  if (sink_) {
    sink_(state.suppressed == 0
              ? line
              : line + " (" + std::to_string(state.suppressed) + " more since the last report)");
  }
  state.last_utime = now_utime;
  state.suppressed = 0;
  return true;
}

}  // namespace pbvs
