#include "estimator_node/joint_history.h"

#include "robot/joint_interpolation.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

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
  // The cubic through the bracket and its outer neighbours where they are evenly spaced,
  // else the straight line (robot/joint_interpolation.h).
  const JointRead none;
  const JointRead outer_before =
      after - 1 != samples_.begin() ? JointRead{(after - 2)->utime, &(after - 2)->position} : none;
  const JointRead outer_after =
      after + 1 != samples_.end() ? JointRead{(after + 1)->utime, &(after + 1)->position} : none;
  query.position = InterpolateJoints(outer_before, {before.utime, &before.position},
                                     {after->utime, &after->position}, outer_after, utime);
  return query;
}

std::optional<JointVector> JointHistory::MeanVelocity(int64_t from_utime, int64_t to_utime,
                                                      int64_t window_us) const {
  constexpr int kMinSamples = 3;  // a quadratic's three coefficients
  if (samples_.empty() || to_utime <= from_utime || window_us <= 0) return std::nullopt;
  const int64_t end_utime = std::min(samples_.back().utime, to_utime);
  const auto first =
      std::lower_bound(samples_.begin(), samples_.end(), end_utime - window_us,
                       [](const Sample& sample, int64_t t) { return sample.utime < t; });
  const auto last =
      std::upper_bound(first, samples_.end(), end_utime,
                       [](int64_t t, const Sample& sample) { return t < sample.utime; });
  const Eigen::Index n = last - first;
  if (n < kMinSamples) return std::nullopt;
  // q(u) = a + b u + c u^2 with u = (t - t_end) / window in [-1, 0], a scale at which the
  // normal equations stay well conditioned whatever the window.
  const double window_s = 1e-6 * static_cast<double>(window_us);
  auto scaled = [&](int64_t utime) {
    return 1e-6 * static_cast<double>(utime - end_utime) / window_s;
  };
  Eigen::MatrixXd A(n, 3);
  Eigen::MatrixXd Y(n, num_joints_);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Sample& sample = *(first + i);
    const double u = scaled(sample.utime);
    A.row(i) << 1.0, u, u * u;
    Y.row(i) = sample.position.transpose();
  }
  const Eigen::MatrixXd coefficients = A.colPivHouseholderQr().solve(Y);
  // (q(u1) - q(u0)) / (u1 - u0) = b + c (u0 + u1), per unit of u; / window for rad/s.
  const double u_sum = scaled(from_utime) + scaled(to_utime);
  const JointVector velocity =
      (coefficients.row(1) + u_sum * coefficients.row(2)).transpose() / window_s;
  if (!velocity.allFinite()) return std::nullopt;
  return velocity;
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
