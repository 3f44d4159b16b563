#include "evaluation/sensor_metrics.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace pbvs {

TrackingAccuracy EvaluateTracking(const std::vector<FeatureFrame>& features,
                                  const std::vector<SimTruth>& truth, int image_width,
                                  int image_height, double edge_margin_px) {
  std::unordered_map<int64_t, const SimTruth*> truth_by_utime;
  for (const SimTruth& t : truth) truth_by_utime[t.utime] = &t;
  TrackingAccuracy accuracy;
  double sum_squares = 0.0;
  std::map<int, std::pair<double, int>> per_label;
  auto inside = [&](const Vector2& uv, double margin) {
    return uv.x() >= margin && uv.y() >= margin && uv.x() <= image_width - 1 - margin &&
           uv.y() <= image_height - 1 - margin;
  };
  for (const FeatureFrame& frame : features) {
    const auto it = truth_by_utime.find(frame.utime);
    if (it == truth_by_utime.end()) {
      ++accuracy.frames_unmatched;
      continue;
    }
    const SimTruth& t = *it->second;
    ++accuracy.frames_matched;
    for (const ImageFeature& feature : frame.features) {
      const auto label_it = std::find(t.labels.begin(), t.labels.end(), feature.label);
      if (label_it == t.labels.end()) continue;
      const int j = static_cast<int>(label_it - t.labels.begin());
      const bool visible = t.visible[j];
      if (!feature.found) {
        if (visible && inside(t.uv.col(j), edge_margin_px)) ++accuracy.missed;
        continue;
      }
      if (!visible) {
        ++accuracy.found_not_visible;
        continue;
      }
      const double error = (feature.uv - t.uv.col(j)).norm();
      for (int k = 0; k < static_cast<int>(t.labels.size()); ++k) {
        if (k != j && t.visible[k] && (feature.uv - t.uv.col(k)).norm() < error) {
          ++accuracy.label_swaps;
          break;
        }
      }
      ++accuracy.features_compared;
      sum_squares += error * error;
      accuracy.max_px = std::max(accuracy.max_px, error);
      per_label[feature.label].first += error * error;
      ++per_label[feature.label].second;
    }
  }
  if (accuracy.features_compared > 0) {
    accuracy.rms_px = std::sqrt(sum_squares / accuracy.features_compared);
  }
  for (const auto& [label, sums] : per_label) {
    accuracy.rms_px_per_label[label] = std::sqrt(sums.first / sums.second);
  }
  return accuracy;
}

EncoderAccuracy EvaluateEncoders(const std::vector<RobotStatus>& status,
                                 const std::vector<SimRobotTruth>& truth) {
  EncoderAccuracy accuracy;
  if (truth.size() < 2) return accuracy;
  double sum_squares = 0.0;
  int terms = 0;
  size_t k = 0;  // truth[k].utime <= status utime < truth[k + 1].utime
  for (const RobotStatus& s : status) {
    const int64_t t = s.joints.utime;
    while (k + 1 < truth.size() && truth[k + 1].utime <= t) ++k;
    if (truth[k].utime > t || k + 1 >= truth.size()) continue;
    const SimRobotTruth& a = truth[k];
    const SimRobotTruth& b = truth[k + 1];
    if (a.position.size() != s.joints.position.size() || b.position.size() != a.position.size()) {
      continue;
    }
    const double span = static_cast<double>(b.utime - a.utime);
    const double w = span > 0.0 ? static_cast<double>(t - a.utime) / span : 0.0;
    const Eigen::VectorXd q_true = (1.0 - w) * a.position + w * b.position;
    const Eigen::VectorXd error = s.joints.position - q_true;
    sum_squares += error.squaredNorm();
    terms += static_cast<int>(error.size());
    accuracy.max_rad = std::max(accuracy.max_rad, error.cwiseAbs().maxCoeff());
    ++accuracy.samples;
  }
  if (terms > 0) accuracy.rms_rad = std::sqrt(sum_squares / terms);
  return accuracy;
}

}  // namespace pbvs
