#include "runtime/rate_limited_log.h"

#include <stdexcept>
#include <utility>

namespace pbvs {
namespace {

RateLimitedLog::Sink StreamSink(std::ostream* out, const std::string& prefix) {
  if (out == nullptr) return {};
  return [out, prefix](const std::string& line) { *out << prefix << line << std::endl; };
}

}  // namespace

RateLimitedLog::RateLimitedLog(Sink sink, int64_t interval_utime)
    : sink_(std::move(sink)), interval_utime_(interval_utime) {
  if (interval_utime < 0) {
    throw std::invalid_argument("RateLimitedLog: expected an interval >= 0 us, received " +
                                std::to_string(interval_utime));
  }
}

RateLimitedLog::RateLimitedLog(std::ostream* out, const std::string& prefix,
                               int64_t interval_utime)
    : RateLimitedLog(StreamSink(out, prefix), interval_utime) {}

bool RateLimitedLog::Log(const std::string& key, const std::string& line, int64_t now_utime) {
  auto [it, first] = keys_.try_emplace(key);
  KeyState& state = it->second;
  ++state.total;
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

void RateLimitedLog::Note(const std::string& line) {
  if (sink_) sink_(line);
}

int64_t RateLimitedLog::total(const std::string& key) const {
  const auto it = keys_.find(key);
  return it == keys_.end() ? 0 : it->second.total;
}

}  // namespace pbvs
