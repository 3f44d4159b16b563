#include "metrics/error_metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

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
    stats.mean = stats.std = stats.median = stats.p95 = stats.max = std::nan("");
    return stats;
  }
  double sum = 0.0;
  for (const double x : finite) sum += x;
  stats.mean = sum / finite.size();
  double squares = 0.0;
  for (const double x : finite) squares += (x - stats.mean) * (x - stats.mean);
  stats.std = finite.size() > 1 ? std::sqrt(squares / (finite.size() - 1)) : 0.0;
  std::sort(finite.begin(), finite.end());
  const size_t n = finite.size();
  stats.median = n % 2 == 1 ? finite[n / 2] : 0.5 * (finite[n / 2 - 1] + finite[n / 2]);
  // Nearest-rank 95th percentile.
  const size_t rank = static_cast<size_t>(std::ceil(0.95 * finite.size()));
  stats.p95 = finite[std::max<size_t>(rank, 1) - 1];
  stats.max = finite.back();
  return stats;
}

double RootMeanSquareOverTrials(const std::vector<Eigen::VectorXd>& samples) {
  double sum = 0.0;
  int count = 0;
  for (const Eigen::VectorXd& sample : samples) {
    for (int i = 0; i < sample.size(); ++i) {
      if (!std::isfinite(sample[i])) continue;
      sum += sample[i] * sample[i];
      ++count;
    }
  }
  return count > 0 ? std::sqrt(sum / count) : std::nan("");
}

Eigen::VectorXd RootMeanSquarePerCoordinate(const std::vector<Eigen::VectorXd>& samples) {
  if (samples.empty()) return Eigen::VectorXd();
  const Eigen::Index n = samples.front().size();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(n);
  Eigen::VectorXi count = Eigen::VectorXi::Zero(n);
  for (const Eigen::VectorXd& sample : samples) {
    for (Eigen::Index i = 0; i < std::min(n, sample.size()); ++i) {
      if (!std::isfinite(sample[i])) continue;
      sum[i] += sample[i] * sample[i];
      ++count[i];
    }
  }
  Eigen::VectorXd rms(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    rms[i] = count[i] > 0 ? std::sqrt(sum[i] / count[i]) : std::nan("");
  }
  return rms;
}

NeesBand MeanNeesBand95(int dof, int trials) {
  if (dof < 1 || trials < 1) {
    throw std::invalid_argument("NEES band: expected dof >= 1 and trials >= 1, received dof " +
                                std::to_string(dof) + " and " + std::to_string(trials) +
                                " trials");
  }
  constexpr double kZ975 = 1.959963984540054;  // the standard normal's 97.5 % quantile
  const double k = static_cast<double>(dof) * trials;
  const double a = 2.0 / (9.0 * k);
  auto quantile = [&](double z) { return k * std::pow(1.0 - a + z * std::sqrt(a), 3); };
  return NeesBand{quantile(-kZ975) / trials, quantile(kZ975) / trials};
}

}  // namespace pbvs
