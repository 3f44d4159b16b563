#pragma once
// Warnings that may repeat every message (a broken driver, a mislabelled target) are printed
// at most once per interval and per kind, with the number of occurrences since the last
// print. Time is whatever clock the caller runs on (the wall clock live, log time in replay),
// so a replay prints the same lines every time.

#include <cstdint>
#include <map>
#include <ostream>
#include <string>

namespace pbvs {

class ThrottledLog {
 public:
  // `out` may be null (count only). `prefix` starts every line, e.g. "pbvs_estimator: ".
  ThrottledLog(std::ostream* out, std::string prefix, int64_t interval_us = 5000000);

  // Prints `what` if nothing of this `kind` was printed in the last interval.
  void Report(const std::string& kind, const std::string& what, int64_t now_utime);
  // Prints unconditionally (state changes worth a line each: initialised, re-initialised).
  void Note(const std::string& what);

  int64_t total(const std::string& kind) const;

 private:
  struct Kind {
    int64_t last_utime = 0;
    bool printed = false;
    int64_t pending = 0;
    int64_t total = 0;
  };
  std::ostream* out_;
  std::string prefix_;
  int64_t interval_us_;
  std::map<std::string, Kind> kinds_;
};

}  // namespace pbvs
