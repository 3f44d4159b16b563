#include "bus/stream_follower.h"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace pbvs {

std::string DescribeStream(uint64_t stream_id, const std::string& source) {
  std::ostringstream out;
  out << "'" << (source.empty() ? std::string("(no source)") : source) << "' (stream " << std::hex
      << std::setw(16) << std::setfill('0') << stream_id << ")";
  return out.str();
}

StreamFollower::StreamFollower(double takeover_s)
    : takeover_utime_(static_cast<int64_t>(std::llround(takeover_s * 1e6))) {
  if (!(takeover_s > 0.0) || !std::isfinite(takeover_s)) {
    throw std::invalid_argument("StreamFollower: takeover_s: expected > 0 s, received " +
                                std::to_string(takeover_s));
  }
}

std::string StreamFollower::followed_source() const {
  return followed_ ? followed_->source : std::string();
}

StreamDecision StreamFollower::Decide(uint64_t stream_id, int64_t sequence,
                                      const std::string& source, int64_t now_utime) {
  StreamDecision decision;
  undo_.reset();
  if (followed_ && followed_->id == stream_id) {
    if (sequence <= followed_->last_sequence) {
      decision.verdict = StreamVerdict::kReplayed;
      decision.reason = "sequence " + std::to_string(sequence) + " of " +
                        DescribeStream(stream_id, source) + " is not after the last accepted " +
                        std::to_string(followed_->last_sequence) + " (replayed or reordered)";
      return decision;
    }
    undo_ = Undo{followed_, false, {}};  // retired_ unchanged on this path
    followed_->last_sequence = sequence;
    followed_->last_utime = now_utime;
    return decision;
  }
  for (const Stream& old : retired_) {
    if (old.id == stream_id && sequence <= old.last_sequence) {
      decision.verdict = StreamVerdict::kReplayed;
      decision.reason = "sequence " + std::to_string(sequence) + " of the earlier stream " +
                        DescribeStream(stream_id, source) +
                        " is not after its last accepted " + std::to_string(old.last_sequence) +
                        " (replayed)";
      return decision;
    }
  }
  Undo undo{followed_, true, retired_};
  if (followed_) {
    const int64_t silent = now_utime - followed_->last_utime;
    if (silent < takeover_utime_) {
      decision.verdict = StreamVerdict::kForeign;
      decision.reason = "second publisher " + DescribeStream(stream_id, source) +
                        " while following " + DescribeStream(followed_->id, followed_->source) +
                        " (last heard " + FormatUtimeSeconds(silent) + " ago; another takes over after " +
                        FormatUtimeSeconds(takeover_utime_) + " of silence)";
      return decision;
    }
    decision.note = "now following " + DescribeStream(stream_id, source) + ", replacing " +
                    DescribeStream(followed_->id, followed_->source) + " (silent for " +
                    FormatUtimeSeconds(silent) + ")";
    retired_.push_front(*followed_);
    if (retired_.size() > kMaxRetired) retired_.pop_back();
  } else {
    decision.note = "following " + DescribeStream(stream_id, source);
  }
  // A stream followed before and now back (its publisher was stopped, not restarted).
  for (auto it = retired_.begin(); it != retired_.end(); ++it) {
    if (it->id == stream_id) {
      retired_.erase(it);
      break;
    }
  }
  followed_ = Stream{stream_id, sequence, now_utime, source};
  undo_ = std::move(undo);
  return decision;
}

void StreamFollower::RevertLast() {
  if (!undo_) return;
  followed_ = std::move(undo_->followed);
  if (undo_->adopted) retired_ = std::move(undo_->retired);
  undo_.reset();
}

std::string FormatUtimeSeconds(int64_t utime) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3) << static_cast<double>(utime) * 1e-6 << " s";
  return out.str();
}

}  // namespace pbvs
