#include "runtime/throttled_log.h"

#include <utility>

namespace pbvs {

ThrottledLog::ThrottledLog(std::ostream* out, std::string prefix, int64_t interval_us)
    : out_(out), prefix_(std::move(prefix)), interval_us_(interval_us) {}

void ThrottledLog::Report(const std::string& kind, const std::string& what, int64_t now_utime) {
  Kind& k = kinds_[kind];
  ++k.total;
  ++k.pending;
  if (k.printed && now_utime - k.last_utime < interval_us_) return;
  if (out_ != nullptr) {
    *out_ << prefix_ << what;
    if (k.pending > 1) *out_ << " (" << k.pending << " such since the last report)";
    *out_ << std::endl;
  }
  k.printed = true;
  k.pending = 0;
  k.last_utime = now_utime;
}

void ThrottledLog::Note(const std::string& what) {
  if (out_ != nullptr) *out_ << prefix_ << what << std::endl;
}

int64_t ThrottledLog::total(const std::string& kind) const {
  const auto it = kinds_.find(kind);
  return it == kinds_.end() ? 0 : it->second.total;
}

}  // namespace pbvs
