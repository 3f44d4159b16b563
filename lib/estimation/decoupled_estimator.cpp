#include "estimation/decoupled_estimator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "estimation/core/pose_from_model.h"
#include "estimation/core/pose_reseed.h"
#include "estimation/core/view_checks.h"
#include "geometry/so3.h"
#include "target/target_frame.h"

namespace pbvs {
namespace {

// The model EKF with the pairs' noise model: the camera and the pixel noise R_k comes from.
ModelEkf MakeModelEkf(const PinholeCamera& camera, const TargetLayout& layout,
                      const EstimatorOptions& options) {
  const PairNoiseModel noise{camera, options.pose_ekf.pixel_std};
  return ModelEkf(layout, options.model_ekf, &noise);
}


constexpr const char* kWho = "decoupled estimator";
constexpr double kDegToRad = M_PI / 180.0;
// chi-square(6 dof) at 0.999: the pose EKF and the model EKF's target pose disagree.
constexpr double kPoseDisagreementChi2 = 22.458;

}  // namespace

DecoupledEstimator::DecoupledEstimator(const PinholeCamera& camera, const TargetLayout& layout,
                                       const Pose& X_EC, const EstimatorOptions& options)
    : camera_(camera),
      layout_(layout),
      X_EC_(X_EC),
      options_(options),
      pose_ekf_(camera, X_EC, options.pose_ekf),
      model_ekf_(MakeModelEkf(camera, layout, options)),
      nis_monitor_(options.nis_monitor),
      start_(camera, layout, X_EC, StartOptionsOf(options)) {
  options_.Validate();
}

bool DecoupledEstimator::model_converged() const {
  if (!model_ekf_.initialized()) return false;
  return model_ekf_.covariance().diagonal().maxCoeff() <
             options_.model_converged_std * options_.model_converged_std &&
         !nis_monitor_.too_large();
}

std::string DecoupledEstimator::consistency_warning() const {
  return nis_monitor_.Describe(options_.pose_ekf.pixel_std);
}

EstimatorFrameReport DecoupledEstimator::ProcessFrame(const View& view) {
  CheckView(kWho, layout_, view, has_frame_, last_utime_);
  EstimatorFrameReport report;
  bool numeric_failure = false;
  try {
    report = Step(view);
  } catch (const std::domain_error&) {
    numeric_failure = true;  // gimbal lock in the ego-motion transition
  }
  // A filter that has left the finite numbers cannot recover by itself: start again.
  if (numeric_failure || (initialized() && !Finite())) {
    Reset();
    report = EstimatorFrameReport();
    report.reset_non_finite = true;
  }
  return report;
}

bool DecoupledEstimator::Finite() const {
  // Every frame: read the filters' own storage, allocate nothing. The model's points are
  // beta_O placed in the layout, finite exactly when beta_O is.
  const int n = layout_.num_free();
  const Eigen::MatrixXd& P_model = model_ekf_.state_covariance();
  return pose_ekf_.state().allFinite() && pose_ekf_.covariance().allFinite() &&
         model_points_O_.allFinite() && model_ekf_.beta_O().allFinite() &&
         (P_model.rows() < n ? P_model.allFinite() : P_model.topLeftCorner(n, n).allFinite());
}

EstimatorFrameReport DecoupledEstimator::Step(const View& view) {
  EstimatorFrameReport report;
  has_frame_ = true;
  if (!initialized()) {
    last_utime_ = view.utime;
    if (const std::optional<StartEstimate> start = start_.Offer(view)) {
      InitializeFrom(start->points_O, start->X_EO, start->model_std, view);
      if (start->method == InitializationMethod::kRough && options_.midpoint_after_rough) {
        midpoint_anchor_ = view;
        midpoint_pending_ = true;
      }
      report.initialized_now = true;
    }
    return report;
  }
  const double dt = 1e-6 * static_cast<double>(view.utime - last_utime_);
  const bool was_still = still_;
  still_ = false;
  if (!history_.empty() && options_.pose_ekf.still_enabled()) {
    const Pose X_EkEkm1 = view.X_BE.inverse() * history_.back().X_BE;
    still_ = X_EkEkm1.translation().norm() < options_.pose_ekf.still_translation &&
             Eigen::AngleAxisd(X_EkEkm1.linear()).angle() < options_.pose_ekf.still_rotation;
  }
  if (was_still && !still_) pose_ekf_.ReleaseRates();
  if (still_) {
    // docs/decoupled_ekf.md, "A precise finish": the arm still, the target static.
    pose_ekf_.PredictStill(view.X_BE.inverse() * history_.back().X_BE);
    ++still_frames_;
  } else if (options_.pose_ekf.ego_motion && !history_.empty()) {
    pose_ekf_.PredictWithEgoMotion(dt, view.X_BE.inverse() * history_.back().X_BE);
  } else {
    pose_ekf_.Predict(dt);
  }
  if (!still_) still_frames_ = 0;
  last_utime_ = view.utime;
  if (tracking_.status() == EstimatorStatus::kLost) ReacquirePose(view, &report);
  if (!report.reacquire_refusal.empty()) {
    // Lost, and what this frame shows contradicts the kept model (a wrong label, another
    // object): the prediction is not corrected with it.
    tracking_.Frame(view.utime, false, options_.lost_timeout);
    history_.push_back(view);
    while (static_cast<int>(history_.size()) > options_.model_update_interval + 1) {
      history_.pop_front();
    }
    ++frames_since_init_;
    return report;
  }
  // The gate (pose_ekf.gate_chi2) needs a model to judge features by: not the initial one
  // (the rough model is planar and cm off, and its errors bias the pose so that good
  // features look like outliers), only one the model EKF has updated, and it allows for that
  // model's remaining uncertainty.
  const bool gate = options_.pose_ekf.gate_chi2 > 0.0 && model_ekf_.num_updates() > 0;
  const PoseUpdateResult update =
      pose_ekf_.Update(view.uv_px, view.found, model_points_O_,
                       gate ? model_ekf_.point_covariances() : std::vector<Matrix3>(), gate);
  ReportPoseUpdate(update, &report);
  tracking_.Frame(view.utime, update.updated, options_.lost_timeout);
  history_.push_back(view);
  while (static_cast<int>(history_.size()) > options_.model_update_interval + 1) {
    history_.pop_front();
  }
  ++frames_since_init_;
  if (midpoint_pending_ && TrySwitchToMidpoint(view)) {
    report.switched_to_midpoint = true;
    return report;
  }
  const bool scheduled = IsModelUpdateFrame(options_.model_update_pairs,
                                            options_.model_update_interval, frames_since_init_);
  const bool retrying = options_.retry_skipped_updates &&
                        options_.model_update_pairs == ModelUpdatePairs::kPaper;
  if (scheduled) frames_retried_ = 0;
  if (scheduled || update_retry_pending_) {
    // With retries, a pair that misses a feature waits for a whole one for half an interval
    // (a whole pair measures every point; the paper's one pair per N frames should not be
    // spent on part of the target), then takes what it has.
    const bool accept_partial = !retrying || 2 * frames_retried_ >= options_.model_update_interval;
    const bool updated = MaybeUpdateModel(accept_partial, &report);
    update_retry_pending_ = !updated && report.model_update_attempted && retrying;
    if (update_retry_pending_) ++frames_retried_;
  }
  return report;
}

void DecoupledEstimator::StartFrom(const StartEstimate& start, const View& view) {
  ValidateStart(layout_, start);
  CheckStartView(kWho, view, has_frame_, last_utime_);
  Reset();
  has_frame_ = true;
  last_utime_ = view.utime;
  InitializeFrom(start.points_O, start.X_EO, start.model_std, view);
}

void DecoupledEstimator::RestartWithHandEye(const Pose& X_EC, const Eigen::VectorXd& beta_O,
                                            const Eigen::MatrixXd& model_covariance,
                                            const Pose& X_BO, const View& view) {
  CheckRigid(X_EC, "decoupled EKF hand-eye restart: X_EC");
  CheckRigid(X_BO, "decoupled EKF hand-eye restart: X_BO");
  const int n = layout_.num_free();
  if (beta_O.size() != n || !beta_O.allFinite() || model_covariance.rows() != n ||
      model_covariance.cols() != n || !model_covariance.allFinite() ||
      !model_covariance.isApprox(model_covariance.transpose(), 1e-9)) {
    std::ostringstream msg;
    msg << "decoupled EKF hand-eye restart: expected a finite model of " << n
        << " coordinates and a finite symmetric " << n << " x " << n
        << " covariance, received " << beta_O.size() << " and " << model_covariance.rows()
        << " x " << model_covariance.cols();
    throw std::invalid_argument(msg.str());
  }
  CheckStartView(kWho, view, has_frame_, last_utime_ - 1);
  const PoseVector rates =
      pose_ekf_.initialized() ? PoseRatesOf(pose_ekf_.state()) : PoseVector::Zero();
  X_EC_ = X_EC;
  pose_ekf_ = PoseEkf(camera_, X_EC_, options_.pose_ekf);
  model_ekf_ = MakeModelEkf(camera_, layout_, options_);
  model_ekf_.Initialize(beta_O, model_covariance, X_BO);
  nis_monitor_.Reset();
  model_points_O_ = model_ekf_.points_O();
  ++model_version_;
  pose_ekf_.Initialize(PoseVectorFromPose(view.X_BE.inverse() * X_BO), rates);
  tracking_.Start(view.utime);
  history_.clear();
  history_.push_back(view);
  has_frame_ = true;
  last_utime_ = std::max(last_utime_, view.utime);
  frames_since_init_ = 0;
  update_retry_pending_ = false;
  frames_retried_ = 0;
  midpoint_anchor_.reset();
  midpoint_pending_ = false;
  still_ = false;
  still_frames_ = 0;
}

void DecoupledEstimator::Reset() {
  pose_ekf_ = PoseEkf(camera_, X_EC_, options_.pose_ekf);
  model_ekf_ = MakeModelEkf(camera_, layout_, options_);
  nis_monitor_.Reset();
  model_points_O_.resize(3, 0);
  history_.clear();
  start_.Reset();
  midpoint_anchor_.reset();
  midpoint_pending_ = false;
  tracking_.Reset();
  frames_since_init_ = 0;
  still_ = false;
  still_frames_ = 0;
}

bool DecoupledEstimator::TrySwitchToMidpoint(const View& view) {
  if (!AllFeaturesFound(view)) return false;
  ModelMeasurement measurement;
  ModelSkip skip;
  if (!BuildModelMeasurement(camera_, layout_, X_EC_, *midpoint_anchor_, view,
                             {options_.pose_ekf.pixel_std, options_.init_min_parallax_deg * kDegToRad},
                             &measurement, &skip)) {
    return false;  // not far enough apart yet (or degenerate): try the next view
  }
  // The midpoint model (eq. 9) in the frame of eq. (8), as for a midpoint start; the pose
  // EKF restarts at the eq. (8) pose but keeps the rates it has learnt.
  const TargetFrame frame = EstablishTargetFrame(layout_, measurement.points_E);
  InitializeFrom(frame.points_O, frame.X_AO, options_.midpoint_initial_model_std, view,
                 PoseRatesOf(pose_ekf_.state()));
  midpoint_anchor_.reset();
  midpoint_pending_ = false;
  return true;
}

void DecoupledEstimator::ReacquirePose(const View& view, EstimatorFrameReport* report) {
  // The target is rigid: the model learnt before the loss still holds, and only the pose,
  // which the constant-velocity prediction has carried away, needs finding again.
  int num_found = 0;
  for (const bool f : view.found) num_found += f ? 1 : 0;
  if (num_found < 4) return;  // nothing to re-acquire from (nor to refuse)
  // The model's largest coordinate std, for every point: the frame-defining points are exact
  // in O by construction, but the pose that best fits the others moves them in the image.
  double model_std = 0.0;
  for (const Matrix3& P : model_ekf_.point_covariances()) {
    model_std = std::max(model_std, std::sqrt(std::max(0.0, P.diagonal().maxCoeff())));
  }
  const std::vector<double> point_std(static_cast<std::size_t>(model_points_O_.cols()), model_std);
  std::string why;
  const std::optional<PoseFromModel> found =
      SolvePoseFromModel(camera_, X_EC_, model_points_O_, point_std, view.uv_px, view.found,
                         options_.pose_ekf.pixel_std, &why);
  if (!found) {
    report->reacquire_refusal = why;
    return;
  }
  pose_ekf_.Initialize(PoseVectorFromPose(found->X_EO));
  report->pose_reacquired = true;
}

void DecoupledEstimator::InitializeFrom(const Eigen::Matrix3Xd& points_O, const Pose& X_EO,
                                        double model_std, const View& view,
                                        const PoseVector& W_EO_dot) {
  const int n = layout_.num_free();
  // The target pose in B from the start (used only by model_ekf.estimate_target_pose): the
  // encoders' X_BE and the start's own X_EO, never the pose EKF's later estimates.
  model_ekf_.Initialize(layout_.ModelVectorFromPoints(points_O),
                        model_std * model_std * Eigen::MatrixXd::Identity(n, n), view.X_BE * X_EO);
  nis_monitor_.Reset();
  model_points_O_ = model_ekf_.points_O();
  ++model_version_;
  pose_ekf_.Initialize(PoseVectorFromPose(X_EO), W_EO_dot);
  tracking_.Start(view.utime);
  history_.clear();
  history_.push_back(view);
  frames_since_init_ = 0;
  update_retry_pending_ = false;
  frames_retried_ = 0;
}

bool DecoupledEstimator::MaybeUpdateModel(bool accept_partial, EstimatorFrameReport* report) {
  if (static_cast<int>(history_.size()) < options_.model_update_interval + 1) return false;
  report->model_update_attempted = true;
  ModelMeasurement measurement;
  ModelPairOptions pair;
  pair.pixel_std = options_.pose_ekf.pixel_std;
  pair.min_parallax = options_.min_parallax_deg * kDegToRad;
  // The points measured in B need no eq. (8) frame: a pair updates what both views hold,
  // once a pair with the frame features has pulled the target pose in from the start's
  // (a first update on a few points leaves X_BO's rotation about them where the rough start
  // had it, and the iterated update then settles there: the 1.5x amplitude study variant
  // went from 0.09 to 2.4 mm).
  pair.require_frame_features =
      !options_.model_ekf.estimate_target_pose || model_ekf_.num_updates() == 0;
  const View& previous = history_.front();
  const View& current = history_.back();
  if (!accept_partial && !pair.require_frame_features) {
    std::string missing;
    for (int j = 0; j < layout_.num_points(); ++j) {
      if (!(previous.found[j] && current.found[j])) {
        missing += (missing.empty() ? "" : ", ") + std::to_string(layout_.labels()[j]);
      }
    }
    if (!missing.empty()) {
      report->model_skip.kind = ModelSkipKind::kFeatureMissing;
      report->model_skip.reason = "feature " + missing +
                                  " missing from a view: waiting for a pair with every feature";
      return false;
    }
  }
  if (!BuildModelMeasurement(camera_, layout_, X_EC_, previous, current, pair, &measurement,
                             &report->model_skip)) {
    return false;
  }
  // Overlapping pairs use each view twice; the filter treats them as independent.
  const double noise_scale = options_.model_update_pairs == ModelUpdatePairs::kEveryFrame
                                 ? options_.overlapping_pairs_noise_scale
                                 : 1.0;
  report->model_update = model_ekf_.Update(measurement, noise_scale);
  nis_monitor_.Add(report->model_update.nis, report->model_update.dof);
  report->model_updated = true;
  model_points_O_ = model_ekf_.points_O();
  ++model_version_;
  if (options_.model_ekf.estimate_target_pose) ReconcilePoseWithModel(history_.back(), report);
  return true;
}

void DecoupledEstimator::ReconcilePoseWithModel(const View& view, EstimatorFrameReport* report) {
  const PoseCovariance& P = pose_ekf_.covariance();
  Eigen::Matrix<double, 6, 6> P_pose;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) P_pose(r, c) = P(PositionIndexOf(r), PositionIndexOf(c));
  }
  const PoseDisagreement check =
      ComparePoseWithTargetPose(pose_ekf_.pose(), P_pose, view.X_BE.inverse(Eigen::Isometry),
                                model_ekf_.X_BO(), model_ekf_.target_pose_covariance());
  report->pose_disagreement = check.mahalanobis_squared;
  if (!(check.mahalanobis_squared > kPoseDisagreementChi2)) return;
  // Start the pose EKF again at the model's pose, keeping its rates and their covariance.
  const PoseState x = PoseStateFrom(check.W_model, PoseRatesOf(pose_ekf_.state()));
  PoseCovariance P_new = PoseCovariance::Zero();
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      P_new(PositionIndexOf(r), PositionIndexOf(c)) = check.Sigma_model(r, c);
      P_new(RateIndexOf(r), RateIndexOf(c)) = P(RateIndexOf(r), RateIndexOf(c));
    }
  }
  pose_ekf_.Initialize(x, P_new);
  report->pose_reseeded = true;
}

}  // namespace pbvs
