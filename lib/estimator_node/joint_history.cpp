#include "estimator_node/joint_history.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pbvs {

const char* ToString(JointLookup lookup) {
  switch (lookup) {
    case JointLookup::kInterpolated:
      return "interpolated";
    case JointLookup::kExtrapolated:
      return "extrapolated";
    case JointLookup::kNotYetCovered:
      return "not yet covered";
    case JointLookup::kTooOld:
      return "too old";
    case JointLookup::kEmpty:
      return "no joint state";
  }
  return "unknown";
}

void JointHistoryOptions::Validate() const {
  if (!std::isfinite(span_s) || span_s <= 0.0) {
    std::ostringstream msg;
    msg << "joint history: span_s: expected a finite number of seconds > 0, received " << span_s;
    throw std::invalid_argument(msg.str());
  }
}

JointHistory::JointHistory(int num_joints, const JointHistoryOptions& options)
    : num_joints_(num_joints), span_us_(std::llround(options.span_s * 1e6)) {
  options.Validate();
  if (num_joints < 1) {
    throw std::invalid_argument("joint history: expected at least 1 joint, received " +
                                std::to_string(num_joints));
  }
}

bool JointHistory::Add(int64_t utime, const JointVector& position) {
  if (position.size() != num_joints_ || !position.allFinite()) {
    std::ostringstream msg;
    msg << "joint history: expected " << num_joints_ << " finite joint positions, received "
        << position.size() << (position.allFinite() ? "" : " with NaN or infinity");
    throw std::invalid_argument(msg.str());
  }
  if (!samples_.empty() && utime <= samples_.back().utime) return false;
  samples_.push_back({utime, position});
  // Keep two samples at least, so that extrapolation has a slope.
  while (samples_.size() > 2 && samples_.front().utime < utime - span_us_) samples_.pop_front();
  return true;
}

JointQuery JointHistory::At(int64_t utime, int64_t max_extrapolation_us) const {
  JointQuery query;
  if (samples_.empty()) return query;  // kEmpty
  if (utime < samples_.front().utime) {
    query.lookup = JointLookup::kTooOld;
    return query;
  }
  const Sample& newest = samples_.back();
  if (utime > newest.utime) {
    if (utime - newest.utime > std::max<int64_t>(max_extrapolation_us, 0)) {
      query.lookup = JointLookup::kNotYetCovered;
      return query;
    }
    query.lookup = JointLookup::kExtrapolated;
    if (samples_.size() < 2) {
      query.position = newest.position;
      return query;
    }
    const Sample& before = samples_[samples_.size() - 2];
    const double s = static_cast<double>(utime - before.utime) /
                     static_cast<double>(newest.utime - before.utime);
    query.position = before.position + s * (newest.position - before.position);
    return query;
  }
  // The first sample at or after utime; the one before it brackets the query.
  const auto after =
      std::lower_bound(samples_.begin(), samples_.end(), utime,
                       [](const Sample& sample, int64_t t) { return sample.utime < t; });
  query.lookup = JointLookup::kInterpolated;
  if (after->utime == utime) {
    query.position = after->position;
    return query;
  }
  const Sample& before = *(after - 1);
  const double s =
      static_cast<double>(utime - before.utime) / static_cast<double>(after->utime - before.utime);
  query.position = before.position + s * (after->position - before.position);
  return query;
}

int64_t JointHistory::oldest_utime() const {
  if (samples_.empty()) throw std::logic_error("joint history: oldest_utime of an empty history");
  return samples_.front().utime;
}

int64_t JointHistory::newest_utime() const {
  if (samples_.empty()) throw std::logic_error("joint history: newest_utime of an empty history");
  return samples_.back().utime;
}

}  // namespace pbvs
