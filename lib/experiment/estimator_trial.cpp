#include "experiment/estimator_trial.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include "estimation/baselines/estimator_factory.h"
#include "metrics/error_metrics.h"

namespace pbvs {
namespace {

// Running sums of the pose errors over the evaluation window.
struct PoseErrorAccumulator {
  PoseVector sum = PoseVector::Zero();
  int count = 0;
  void Add(const PoseVector& errors) {
    sum += errors;
    ++count;
  }
  PoseVector Mean() const {
    return count > 0 ? PoseVector(sum / count) : PoseVector::Constant(std::nan(""));
  }
};

// One estimator and its bookkeeping during a trial.
struct RunningEstimator {
  std::unique_ptr<TargetEstimator> estimator;
  EstimatorTrialRecord record;
  PoseErrorAccumulator pose_errors;
  double last_bad_time = 0.0;  // the last time the model RMS was at or above converge_rms
  double nis_per_dof_sum = 0.0;
  int interval = 1;     // its model_update_interval N
  bool failed = false;  // threw: no more frames
  std::chrono::steady_clock::duration busy{};
};

EstimatorOptions WithStart(EstimatorOptions options, StartMethod start) {
  if (start == StartMethod::kRough) options.initialization = InitializationMethod::kRough;
  if (start == StartMethod::kMidpoint) options.initialization = InitializationMethod::kMidpoint;
  return options;
}

// The true model and pose with Gaussian errors of the scenario's start stds.
StartEstimate PerturbedTruth(const Scenario& scenario, const TargetLayout& layout,
                             const Eigen::Matrix3Xd& true_points_O, const Pose& X_EO_true,
                             std::mt19937_64* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd beta = layout.ModelVectorFromPoints(true_points_O);
  for (int i = 0; i < beta.size(); ++i) beta[i] += scenario.start.model_std * normal(*rng);
  PoseVector W = PoseVectorFromPose(X_EO_true);
  for (int i = 0; i < 3; ++i) W[i] += scenario.start.position_std * normal(*rng);
  for (int i = 3; i < 6; ++i) W[i] += scenario.start.angle_std * normal(*rng);
  return StartEstimate{layout.PointsFromModelVector(beta), PoseFromVector(W),
                       scenario.start.model_std, InitializationMethod::kRough};
}

double Nees(const TargetLayout& layout, const TargetEstimator& estimator,
            const Eigen::Matrix3Xd& true_points_O) {
  const Eigen::MatrixXd P = estimator.model_covariance();
  if (P.size() == 0 || P.isZero(0.0)) return std::nan("");
  const Eigen::VectorXd e = estimator.beta_O() - layout.ModelVectorFromPoints(true_points_O);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(P);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return std::nan("");
  return e.dot(ldlt.solve(e));
}

void MarkFailed(RunningEstimator* run, const std::string& why) {
  run->failed = true;
  run->record.diverged = true;
  run->record.divergence_reason = why;
}

}  // namespace

int PrimaryEstimatorIndex(const Scenario& scenario) {
  for (size_t i = 0; i < scenario.estimators.size(); ++i) {
    if (scenario.estimators[i].method == EstimatorMethod::kDecoupled) return static_cast<int>(i);
  }
  return -1;
}

TrialRecord RunEstimatorTrial(const Scenario& scenario, const ViewSimulator& simulator,
                              const std::vector<JointVector>& trajectory, uint64_t seed,
                              const std::vector<JointVector>* encoder) {
  if (encoder != nullptr && encoder->size() != trajectory.size()) {
    throw std::invalid_argument("RunEstimatorTrial: expected an encoder reading per frame (" +
                                std::to_string(trajectory.size()) + "), received " +
                                std::to_string(encoder->size()));
  }
  std::mt19937_64 rng(seed);
  const TargetLayout& layout = simulator.layout();
  const Eigen::Matrix3Xd& truth = simulator.true_points_O();
  const int primary = PrimaryEstimatorIndex(scenario);
  std::vector<RunningEstimator> runs(scenario.estimators.size());
  for (size_t k = 0; k < runs.size(); ++k) {
    const ScenarioEstimator& config = scenario.estimators[k];
    const EstimatorOptions options = WithStart(config.options, scenario.start.method);
    runs[k].estimator = MakeEstimator(config.method, simulator.camera(), layout,
                                      scenario.camera.X_EC, options, truth);
    runs[k].record.name = config.name;
    runs[k].interval = options.model_update_interval;
  }
  const int64_t frame_period_us = static_cast<int64_t>(std::llround(1e6 / scenario.camera_rate));
  const int history_every = std::max(
      1,
      static_cast<int>(std::lround(scenario.evaluation.history_interval * scenario.camera_rate)));
  TrialRecord trial;
  for (size_t i = 0; i < trajectory.size(); ++i) {
    const int frame_index = static_cast<int>(i);
    const int64_t utime = static_cast<int64_t>(i) * frame_period_us;
    const double t = static_cast<double>(i) / scenario.camera_rate;
    SimulatedFrame frame = simulator.Simulate(
        utime, trajectory[i], &rng, encoder != nullptr ? &(*encoder)[i] : nullptr);
    const bool hidden = scenario.loss.Hides(t);
    if (hidden) {
      frame.view.found.assign(frame.view.found.size(), false);
      frame.view.uv_px.setConstant(std::nan(""));
    }
    trial.views.push_back(frame.view);
    trial.X_BC_true.push_back(frame.X_BE_true * scenario.camera.X_EC);
    std::optional<StartEstimate> perturbed;
    if (i == 0 && scenario.start.method == StartMethod::kPerturbedTruth) {
      perturbed = PerturbedTruth(scenario, layout, truth, frame.X_EO_true, &rng);
    }
    for (size_t k = 0; k < runs.size(); ++k) {
      RunningEstimator& run = runs[k];
      EstimatorTrialRecord& record = run.record;
      if (run.failed) continue;
      TargetEstimator& estimator = *run.estimator;
      EstimatorFrameReport report;
      const auto start = std::chrono::steady_clock::now();
      try {
        if (perturbed) {
          estimator.StartFrom(*perturbed, frame.view);
          report.initialized_now = true;
        } else {
          report = estimator.ProcessFrame(frame.view);
        }
      } catch (const std::exception& e) {
        MarkFailed(&run, std::string("threw: ") + e.what());
        continue;
      }
      run.busy += std::chrono::steady_clock::now() - start;
      if (report.initialized_now) {
        record.initialized = true;
        record.start_frame = frame_index;
        record.start_model_errors = ModelCoordinateErrors(layout, estimator.points_O(), truth);
        record.start_pose_errors = PoseVectorErrors(estimator.X_EO(), frame.X_EO_true);
        if (static_cast<int>(k) == primary) {
          trial.has_start = true;
          trial.start_points_O = estimator.points_O();
          trial.start_X_BO = frame.view.X_BE * estimator.X_EO();
        }
      }
      if (report.model_updated) {
        ++record.model_updates;
        record.consumed_frames.push_back(frame_index - run.interval);
        record.consumed_frames.push_back(frame_index);
        if (report.model_update.dof > 0) {
          run.nis_per_dof_sum += report.model_update.nis / report.model_update.dof;
        }
      }
      const bool started = estimator.initialized();
      const Eigen::VectorXd errors =
          started ? ModelCoordinateErrors(layout, estimator.points_O(), truth)
                  : Eigen::VectorXd::Constant(layout.num_free(), std::nan(""));
      const double rms = RootMeanSquare(errors);
      if (scenario.loss.active()) {
        const FeatureLoss& loss = scenario.loss;
        const double dt = 1.0 / scenario.camera_rate;
        const double back = loss.at + loss.duration;
        if (t < loss.at && t + dt >= loss.at) record.loss_rms_before = rms;
        if (t >= loss.at && std::isnan(record.loss_lost_after) &&
            estimator.status() == EstimatorStatus::kLost) {
          record.loss_lost_after = t - loss.at;
        }
        if (t >= back && std::isnan(record.loss_reacquired_after) &&
            estimator.status() == EstimatorStatus::kTracking) {
          record.loss_reacquired_after = t - back;
        }
        if (t >= back + loss.judge_after && std::isnan(record.loss_rms_after)) {
          record.loss_rms_after = rms;
        }
      }
      if (!started || !(rms < scenario.evaluation.converge_rms)) run.last_bad_time = t;
      if (frame_index % history_every == 0) record.history_rms.push_back(rms);
      if (frame_index % run.interval == 0) record.update_errors.push_back(errors);
      if (started && t >= scenario.evaluation.pose_error_after) {
        run.pose_errors.Add(PoseVectorErrors(estimator.X_EO(), frame.X_EO_true));
      }
      if (i + 1 == trajectory.size()) record.final_model_errors = errors;
    }
  }
  const double end_time = static_cast<double>(trajectory.size() - 1) / scenario.camera_rate;
  for (size_t k = 0; k < runs.size(); ++k) {
    RunningEstimator& run = runs[k];
    EstimatorTrialRecord& record = run.record;
    // The augmented-state and dual EKFs update the model on every image from their start.
    const EstimatorMethod method = scenario.estimators[k].method;
    if (record.initialized &&
        (method == EstimatorMethod::kAugmented || method == EstimatorMethod::kDual)) {
      for (int i = record.start_frame; i < static_cast<int>(trajectory.size()); ++i) {
        record.consumed_frames.push_back(i);
      }
    }
    record.pose_errors = run.pose_errors.Mean();
    record.seconds_per_frame =
        std::chrono::duration<double>(run.busy).count() / static_cast<double>(trajectory.size());
    if (record.model_updates > 0)
      record.mean_nis_per_dof = run.nis_per_dof_sum / record.model_updates;
    std::sort(record.consumed_frames.begin(), record.consumed_frames.end());
    record.consumed_frames.erase(
        std::unique(record.consumed_frames.begin(), record.consumed_frames.end()),
        record.consumed_frames.end());
    if (run.failed) {
      record.final_model_errors = Eigen::VectorXd::Constant(layout.num_free(), std::nan(""));
      continue;
    }
    const TargetEstimator& estimator = *run.estimator;
    record.final_nees = Nees(layout, estimator, truth);
    record.final_model_error = estimator.beta_O() - layout.ModelVectorFromPoints(truth);
    record.final_model_covariance = estimator.model_covariance();
    const double final_rms = RootMeanSquare(record.final_model_errors);
    // Converged from the first frame after the last one at or above the threshold.
    if (record.initialized && run.last_bad_time < end_time) {
      record.time_to_converge = run.last_bad_time + 1.0 / scenario.camera_rate;
    }
    record.converged = std::isfinite(record.time_to_converge) &&
                       record.time_to_converge <= scenario.evaluation.converge_within &&
                       final_rms < scenario.evaluation.final_rms;
    if (!record.initialized) {
      record.diverged = true;
      record.divergence_reason = "never initialised";
    } else if (!std::isfinite(final_rms) || !estimator.pose().allFinite()) {
      record.diverged = true;
      record.divergence_reason = "estimate not finite";
    } else if (final_rms > scenario.evaluation.divergence_rms) {
      record.diverged = true;
      record.divergence_reason = "final model RMS above divergence_rms";
    } else if (estimator.status() != EstimatorStatus::kTracking) {
      record.diverged = true;
      record.divergence_reason =
          std::string("status ") + ToString(estimator.status()) + " at the end";
    }
  }
  for (RunningEstimator& run : runs) trial.estimators.push_back(std::move(run.record));
  return trial;
}

}  // namespace pbvs
