#include "experiment/error_metrics.h"

#include <algorithm>
#include <cmath>

#include "geometry/roll_pitch_yaw.h"

namespace pbvs {

Eigen::VectorXd ModelCoordinateErrors(const TargetLayout& layout,
                                      const Eigen::Matrix3Xd& points_O_estimated,
                                      const Eigen::Matrix3Xd& points_O_true) {
  return (layout.ModelVectorFromPoints(points_O_estimated) -
          layout.ModelVectorFromPoints(points_O_true))
      .cwiseAbs();
}

double RootMeanSquare(const Eigen::VectorXd& errors) {
  return errors.size() == 0 ? 0.0 : std::sqrt(errors.squaredNorm() / errors.size());
}

PoseVector PoseVectorErrors(const Pose& X_estimated, const Pose& X_true) {
  const PoseVector W_hat = PoseVectorFromPose(X_estimated);
  const PoseVector W_true = PoseVectorFromPose(X_true);
  PoseVector errors;
  for (int i = 0; i < 6; ++i) {
    const double difference = W_hat[i] - W_true[i];
    errors[i] = std::abs(i < 3 ? difference : WrapAngle(difference));
  }
  return errors;
}

SampleStatistics Summarize(const std::vector<double>& samples) {
  std::vector<double> finite;
  for (const double x : samples) {
    if (std::isfinite(x)) finite.push_back(x);
  }
  SampleStatistics stats;
  stats.count = static_cast<int>(finite.size());
  if (finite.empty()) {
    stats.mean = stats.std = stats.p95 = stats.max = std::nan("");
    return stats;
  }
  double sum = 0.0;
  for (const double x : finite) sum += x;
  stats.mean = sum / finite.size();
  double squares = 0.0;
  for (const double x : finite) squares += (x - stats.mean) * (x - stats.mean);
  stats.std = finite.size() > 1 ? std::sqrt(squares / (finite.size() - 1)) : 0.0;
  std::sort(finite.begin(), finite.end());
  // Nearest-rank 95th percentile.
  const size_t rank = static_cast<size_t>(std::ceil(0.95 * finite.size()));
  stats.p95 = finite[std::max<size_t>(rank, 1) - 1];
  stats.max = finite.back();
  return stats;
}

}  // namespace pbvs
