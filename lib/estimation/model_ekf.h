#pragma once
// The target model EKF (paper section IV, eq. 14-15): state beta_O, the 3p-6 free model
// coordinates; A1 = I (the points are fixed in O) and no process noise; measurement the
// triangulated points of a view pair with the decoupled output equation (model_measurement.h).

#include <vector>

#include <Eigen/Core>

#include "estimation/model_measurement.h"
#include "target/target_layout.h"

namespace pbvs {

struct ModelEkfOptions {
  // Measurement covariance inflation (1 = the propagated pixel noise as it is).
  double measurement_noise_scale = 1.0;
  // R_k with the frame's own uncertainty (ModelResidualCovariance) rather than only the
  // triangulated points' covariance.
  bool frame_noise = true;
  void Validate() const;
};

struct ModelUpdateResult {
  double innovation_rms = 0.0;   // m
  double nis = 0.0;              // normalised innovation squared
  int dof = 0;                   // its degrees of freedom
};

class ModelEkf {
 public:
  ModelEkf(const TargetLayout& layout, const ModelEkfOptions& options);

  void Initialize(const Eigen::VectorXd& beta_O, const Eigen::MatrixXd& P);
  bool initialized() const { return initialized_; }

  // Prediction with A1 = I leaves beta and P unchanged; the update is the paper's K, beta,
  // P equations with R_k from the measurement.
  ModelUpdateResult Update(const ModelMeasurement& z);

  const Eigen::VectorXd& beta_O() const { return beta_; }
  const Eigen::MatrixXd& covariance() const { return P_; }
  Eigen::Matrix3Xd points_O() const { return layout_.PointsFromModelVector(beta_); }
  // Std of each point coordinate (3 x p, zero for the coordinates the frame fixes).
  Eigen::Matrix3Xd points_std() const;
  // Covariance of each point in O (3 x 3 per point, layout order; zero rows and columns for
  // the coordinates the frame fixes), from P's blocks; all zero before Initialize.
  std::vector<Matrix3> point_covariances() const;
  int num_updates() const { return num_updates_; }
  const TargetLayout& layout() const { return layout_; }

 private:
  TargetLayout layout_;
  ModelEkfOptions options_;
  Eigen::VectorXd beta_;
  Eigen::MatrixXd P_;
  bool initialized_ = false;
  int num_updates_ = 0;
};

}  // namespace pbvs
