#pragma once
// The one rate-limited log of every process: a warning that may repeat at the bus rate (a
// broken driver, a mislabelled target, a flood of bad messages) is written at most once per
// interval and per key, and the next line says how many were held back in between. Time is
// whatever clock the caller runs on (the wall clock live, log time in a replay), so a replay
// writes the same lines every time. State changes worth a line each go through Note.

#include <cstdint>
#include <functional>
#include <map>
#include <ostream>
#include <string>

namespace pbvs {

class RateLimitedLog {
 public:
  using Sink = std::function<void(const std::string& line)>;

  // Lines to `sink` (may be empty: count only); interval_utime in us, >= 0.
  RateLimitedLog(Sink sink, int64_t interval_utime);
  // Lines to `out` (may be null: count only), each starting with `prefix` (e.g.
  // "pbvs_estimator: ") and flushed.
  RateLimitedLog(std::ostream* out, const std::string& prefix, int64_t interval_utime = 5000000);

  // Writes `line` if no line with this key was written in the last interval before now_utime,
  // appending " (N more since the last report)" when N were held back. Returns whether it
  // wrote. A clock step backwards writes at once rather than silence the key for the step.
  bool Log(const std::string& key, const std::string& line, int64_t now_utime);
  // Writes unconditionally (state changes: initialised, re-initialised, a stream followed).
  void Note(const std::string& line);

  // Lines logged with this key, written or held back.
  int64_t total(const std::string& key) const;

 private:
  struct KeyState {
    int64_t last_utime = 0;
    int64_t suppressed = 0;
    int64_t total = 0;
  };
  Sink sink_;
  int64_t interval_utime_ = 0;
  std::map<std::string, KeyState> keys_;
};

}  // namespace pbvs
