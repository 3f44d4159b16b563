#pragma once
// Error measures of the experiments: per-coordinate model errors, pose errors per axis, and
// summary statistics over Monte Carlo trials.

#include <vector>

#include <Eigen/Core>

#include "geometry/pose.h"
#include "target/target_layout.h"

namespace pbvs {

// |beta_hat - beta_true| per free coordinate (m), in the layout's order.
Eigen::VectorXd ModelCoordinateErrors(const TargetLayout& layout,
                                      const Eigen::Matrix3Xd& points_O_estimated,
                                      const Eigen::Matrix3Xd& points_O_true);
double RootMeanSquare(const Eigen::VectorXd& errors);

// Absolute per-axis errors [|dX| |dY| |dZ| (m), |dphi| |dtheta| |dpsi| (rad)] of the paper's
// pose vector, angle differences wrapped to [-pi, pi).
PoseVector PoseVectorErrors(const Pose& X_estimated, const Pose& X_true);

struct SampleStatistics {
  double mean = 0.0;
  double std = 0.0;
  double median = 0.0;
  double p95 = 0.0;
  double max = 0.0;
  int count = 0;
};
// Statistics of the finite samples (non-finite ones are left out of every figure).
SampleStatistics Summarize(const std::vector<double>& samples);

// sqrt of the mean of the squares of every finite entry of every sample: the RMS error over
// trials and coordinates, comparable with the RMS of sqrt(CRLB) (NaN if there is none).
double RootMeanSquareOverTrials(const std::vector<Eigen::VectorXd>& samples);
// The same per coordinate.
Eigen::VectorXd RootMeanSquarePerCoordinate(const std::vector<Eigen::VectorXd>& samples);

// The 95 % band of the mean over `trials` independent normalised estimation errors squared
// of a consistent estimator with `dof` degrees of freedom: the 2.5 % and 97.5 % quantiles of
// chi-square(trials * dof) / trials (Wilson-Hilferty approximation, within 0.1 % for
// trials * dof >= 30).
struct NeesBand {
  double lower = 0.0;
  double upper = 0.0;
};
NeesBand MeanNeesBand95(int dof, int trials);

}  // namespace pbvs
