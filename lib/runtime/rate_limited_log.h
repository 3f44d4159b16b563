#pragma once
// Keeps a log readable when a bad input repeats at the bus rate: at most one line per key
// per interval, and the next line says how many were held back in between.

#include <cstdint>
#include <functional>
#include <map>
#include <string>

namespace pbvs {

class RateLimitedLog {
 public:
  using Sink = std::function<void(const std::string& line)>;

  // sink may be empty (nothing is written); interval_utime in us, >= 0.
  RateLimitedLog(Sink sink, int64_t interval_utime);

  // Writes `line` if no line with this key was written in the last interval before
  // now_utime, appending " (N more since the last report)" when some were held back.
  // Returns whether it wrote.
  bool Log(const std::string& key, const std::string& line, int64_t now_utime);

 private:
  struct KeyState {
    int64_t last_utime = 0;
    int64_t suppressed = 0;
  };
  Sink sink_;
  int64_t interval_utime_ = 0;
  std::map<std::string, KeyState> keys_;
};

}  // namespace pbvs
