#pragma once
// Per-frame processing time over a reporting interval (mean and max), for the tracker's
// periodic log line.

#include <algorithm>
#include <cstdint>

namespace pbvs {

class FrameTiming {
 public:
  void Add(double milliseconds) {
    ++count_;
    sum_ms_ += milliseconds;
    max_ms_ = std::max(max_ms_, milliseconds);
  }
  void Clear() { *this = FrameTiming(); }

  int64_t count() const { return count_; }
  double mean_ms() const { return count_ > 0 ? sum_ms_ / static_cast<double>(count_) : 0.0; }
  double max_ms() const { return max_ms_; }

 private:
  int64_t count_ = 0;
  double sum_ms_ = 0.0;
  double max_ms_ = 0.0;
};

}  // namespace pbvs
