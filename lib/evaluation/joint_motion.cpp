#include "evaluation/joint_motion.h"

namespace pbvs {
namespace {

struct Rate {
  double t = 0.0;  // s, midpoint of the span
  Eigen::VectorXd value;
};

// d(value)/dt over consecutive spans of at least span_s: (t_i, v_i) -> rates.
template <typename Sample, typename Time, typename Value>
std::vector<Rate> Differentiate(const std::vector<Sample>& samples, double span_s, Time time,
                                Value value) {
  std::vector<Rate> rates;
  size_t j = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    while (j < samples.size() && time(samples[j]) - time(samples[i]) < span_s) ++j;
    if (j == samples.size()) break;
    const double dt = time(samples[j]) - time(samples[i]);
    rates.push_back({0.5 * (time(samples[i]) + time(samples[j])),
                     (value(samples[j]) - value(samples[i])) / dt});
  }
  return rates;
}

Eigen::VectorXd MaxAbs(const std::vector<Rate>& rates, Eigen::Index n) {
  Eigen::VectorXd peak = Eigen::VectorXd::Zero(n);
  for (const Rate& rate : rates) peak = peak.cwiseMax(rate.value.cwiseAbs());
  return peak;
}

}  // namespace

JointMotionPeaks EvaluateJointMotion(const std::vector<SimRobotTruth>& truth, double span_s) {
  JointMotionPeaks peaks;
  std::vector<const SimRobotTruth*> samples;
  for (const SimRobotTruth& t : truth) {
    if (!samples.empty() && (t.position.size() != samples.front()->position.size() ||
                             t.utime <= samples.back()->utime)) {
      continue;
    }
    samples.push_back(&t);
  }
  peaks.samples = static_cast<int>(samples.size());
  if (samples.empty()) return peaks;
  const Eigen::Index n = samples.front()->position.size();
  const std::vector<Rate> speeds = Differentiate(
      samples, span_s, [](const SimRobotTruth* s) { return 1e-6 * static_cast<double>(s->utime); },
      [](const SimRobotTruth* s) { return Eigen::VectorXd(s->position); });
  const std::vector<Rate> accelerations = Differentiate(
      speeds, span_s, [](const Rate& r) { return r.t; }, [](const Rate& r) { return r.value; });
  peaks.max_speed = MaxAbs(speeds, n);
  peaks.max_acceleration = MaxAbs(accelerations, n);
  return peaks;
}

}  // namespace pbvs
