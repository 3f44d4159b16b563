#pragma once
// The target model EKF (paper section IV, eq. 14-15): state beta_O, the 3p-6 free model
// coordinates; A1 = I (the points are fixed in O) and no process noise; measurement the
// triangulated points of a view pair with the decoupled output equation (model_measurement.h).
//
// Option estimate_target_pose (not in the paper, docs/decoupled_ekf.md "Target pose in the
// state"): the state is [beta_O; delta], delta the 6-dof perturbation of the target pose
// X_BO (constant, no process noise), and the measurement the triangulated points in the base
// B (base_point_measurement.h), so that every pair refines one target pose instead of
// re-estimating its own eq. (8) frame. The filter still never sees the pose EKF's estimate.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "camera/pinhole_camera.h"
#include "estimation/core/base_point_measurement.h"
#include "estimation/core/model_measurement.h"
#include "geometry/pose.h"
#include "target/target_layout.h"

namespace pbvs {

struct ModelEkfOptions {
  // Measurement covariance inflation (1 = the propagated pixel noise as it is).
  double measurement_noise_scale = 1.0;
  // R_k with the frame's own uncertainty (ModelResidualCovariance) rather than only the
  // triangulated points' covariance. Not used with estimate_target_pose (no eq. 8 frame).
  bool frame_noise = true;
  // State [beta_O; X_BO perturbation], measurement the triangulated points in B.
  bool estimate_target_pose = false;
  // Prior std of X_BO's perturbation around the start estimate X_BE * X_EO (in O).
  double initial_target_position_std = 0.05;  // m
  double initial_target_angle_std = 0.5;      // rad
  // estimate_target_pose only. 0: the iterated EKF (each pair linearised once, at its own
  // update). W > 0: every update re-solves the window's prior and all of its
  // pairs together (Gauss-Newton on their MAP), so each pair is re-linearised at the newest
  // estimate, and the start's guess stops counting as information once the pairs carry 100
  // times its information in every direction (the first window grows to 4 W pairs while it
  // counts). When W pairs are in, they are folded into the posterior (linearised at the estimate
  // they all agree on) and the next window begins with it as prior. The first pairs, made
  // around the rough start, are so never summarised at that start. Cost per update O(W p^2).
  int relinearisation_window = 0;
  // estimate_target_pose only. R_k of a pair evaluated at the estimate's prediction of its
  // points (the triangulation's noise model at the exact images of X_BO * p_O,j, midpoint.h)
  // rather than at the pair's own noisy midpoints, and, with a window, re-evaluated for all
  // of the window's pairs at the estimate they agree on before they are folded. At the noisy
  // midpoint a pair's weight depends on its own error (a point triangulated too near gets a
  // too small variance, which grows as about the fourth power of depth), and the fused model
  // is biased by an amount that does not average out: NEES/dof 1.4 where the bundle
  // adjustment's is 1.0 (docs/decoupled_ekf.md, "Where R_k is evaluated"). Needs the pairs'
  // noise model: the ModelEkf constructor's camera and pixel_std.
  bool noise_at_estimate = false;
  // Throws std::invalid_argument naming the field that is wrong.
  void Validate() const;
};

struct ModelUpdateResult {
  double innovation_rms = 0.0;   // m
  double nis = 0.0;              // normalised innovation squared
  int dof = 0;                   // its degrees of freedom
};

// What a pair's R_k is made of besides the geometry: the camera and its pixel noise
// (options.noise_at_estimate).
struct PairNoiseModel {
  PinholeCamera camera;
  double pixel_std = 0.5;  // px
};

class ModelEkf {
 public:
  // noise: required with options.noise_at_estimate (std::invalid_argument otherwise).
  ModelEkf(const TargetLayout& layout, const ModelEkfOptions& options,
           const PairNoiseModel* noise = nullptr);

  // The model prior. Throws std::logic_error with estimate_target_pose, which needs X_BO.
  void Initialize(const Eigen::VectorXd& beta_O, const Eigen::MatrixXd& P);
  // The model prior and the start estimate of the target pose in B (used only with
  // estimate_target_pose, with the options' initial_target_*_std, independent of beta_O).
  void Initialize(const Eigen::VectorXd& beta_O, const Eigen::MatrixXd& P, const Pose& X_BO);
  bool initialized() const { return initialized_; }

  // Prediction with A1 = I leaves the state and P unchanged; the update is the paper's K,
  // beta, P equations with R_k from the measurement times noise_scale (an extra inflation for
  // this update, e.g. for pairs that share views) times measurement_noise_scale. With
  // estimate_target_pose the update iterates (Gauss-Newton, the iterated EKF) because the
  // first pair may have to turn a start pose that is tens of degrees off.
  ModelUpdateResult Update(const ModelMeasurement& z, double noise_scale = 1.0);

  const Eigen::VectorXd& beta_O() const { return beta_; }
  // Covariance of beta_O ((3p-6) x (3p-6)).
  Eigen::MatrixXd covariance() const;
  // The whole state's covariance: that of beta_O, or of [beta_O; delta] (estimate_target_pose).
  const Eigen::MatrixXd& state_covariance() const { return P_; }
  // estimate_target_pose: the target pose estimate and the covariance of its perturbation.
  const Pose& X_BO() const { return X_BO_; }
  Eigen::Matrix<double, 6, 6> target_pose_covariance() const;
  Eigen::Matrix3Xd points_O() const { return layout_.PointsFromModelVector(beta_); }
  // Std of each point coordinate (3 x p, zero for the coordinates the frame fixes).
  Eigen::Matrix3Xd points_std() const;
  // Covariance of each point in O (3 x 3 per point, layout order; zero rows and columns for
  // the coordinates the frame fixes), from P's blocks; all zero before Initialize.
  std::vector<Matrix3> point_covariances() const;
  int num_updates() const { return num_updates_; }
  // Pairs in the current re-linearisation window (0 without one).
  int window_size() const { return static_cast<int>(window_.size()); }
  const TargetLayout& layout() const { return layout_; }
  const ModelEkfOptions& options() const { return options_; }

 private:
  ModelUpdateResult UpdateInTargetFrame(const ModelMeasurement& z, double noise_scale);
  ModelUpdateResult UpdateInBase(const ModelMeasurement& z, double noise_scale);
  // relinearisation_window > 0: the window's MAP, its covariance carried to the new estimate.
  ModelUpdateResult UpdateInWindow(const ModelMeasurement& z, double noise_scale);
  // The window's prior becomes the current estimate and P; no pairs in it. prior_is_guess:
  // the start's (the first window after Initialize), else a posterior of real pairs.
  void StartWindow(bool prior_is_guess);

  // A pair kept for re-linearisation: its triangulated points in B and the information of
  // each (R is block diagonal, a 3x3 block per point).
  struct WindowPair {
    std::vector<int> point_indices;
    Eigen::VectorXd p_B;
    std::vector<Matrix3> information;  // R_j^-1
    Pose X_BC_previous, X_BC_current;  // the cameras, for R_j at another point
    double scale = 1.0;                // the update's noise scale
  };
  // The measurement's R_k (3m x 3m, block diagonal), at its own midpoints or, with
  // noise_at_estimate, at (beta, X_BO)'s prediction of them. Times the update's scale.
  Eigen::MatrixXd PairCovariance(const ModelMeasurement& z, const BasePointMeasurement& m,
                                 const Eigen::VectorXd& beta, const Pose& X_BO,
                                 double scale) const;
  // Gauss-Newton on the window's MAP from anchor_dx_: the solution in anchor_dx_, beta_ and
  // X_BO_, its covariance in P_. The first window's guess stops counting once the pairs carry
  // guess_outweighed times its information in every direction.
  void SolveWindow(double guess_outweighed);
  // The window's normal equations in the local chart at (beta, X_BO): A += H^T W H,
  // b += H^T W r over its pairs, point by point (each touches only its own free coordinates
  // and the 6 of the pose).
  void AccumulateWindow(const Eigen::VectorXd& beta, const Pose& X_BO, Eigen::MatrixXd* A,
                        Eigen::VectorXd* b) const;

  TargetLayout layout_;
  ModelEkfOptions options_;
  std::optional<PairNoiseModel> noise_;
  Eigen::VectorXd beta_;
  Pose X_BO_ = Pose::Identity();
  Eigen::MatrixXd P_;
  std::vector<int> free_column_;  // 3j + axis -> its index in beta_O, -1 if the frame fixes it
  // The window's prior (relinearisation_window > 0): its mean, its information in its own
  // chart, the current estimate's coordinates in that chart, and the window's pairs.
  Eigen::VectorXd anchor_beta_;
  Pose anchor_X_BO_ = Pose::Identity();
  Eigen::MatrixXd anchor_information_;
  Eigen::VectorXd anchor_dx_;
  std::vector<WindowPair> window_;
  bool prior_is_guess_ = false;  // the window's prior is the start's guess (first window)
  bool prior_dropped_ = false;   // and the pairs now outweigh it in every direction
  bool initialized_ = false;
  int num_updates_ = 0;
};

}  // namespace pbvs
