#include "experiment/dekf_experiment.h"

#include <chrono>
#include <cmath>
#include <random>

#include "analysis/cramer_rao.h"
#include "estimation/decoupled_estimator.h"
#include "experiment/error_metrics.h"
#include "experiment/view_simulator.h"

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

struct TrialRecord {
  std::vector<Eigen::VectorXd> model_errors;  // per frame
  Eigen::VectorXd rough_model_errors;
  PoseVector rough_pose_errors;
  PoseVector dekf_pose_errors, ideal_pose_errors;
  double time_to_converge = std::nan("");
  bool converged = false;
  bool initialized = false;
};

TrialRecord RunTrial(const Scenario& scenario, const ViewSimulator& simulator,
                     const std::vector<JointVector>& trajectory, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const TargetLayout& layout = simulator.layout();
  DecoupledEstimator estimator(simulator.camera(), layout, scenario.camera.X_EC,
                               scenario.estimator);
  PoseEkf ideal(simulator.camera(), scenario.camera.X_EC, scenario.estimator.pose_ekf);
  PoseErrorAccumulator dekf_errors, ideal_errors;
  TrialRecord record;
  const int64_t frame_period_us = static_cast<int64_t>(std::llround(1e6 / scenario.camera_rate));
  int64_t last_utime = 0;
  Pose last_X_BE = Pose::Identity();  // the encoders' end-effector pose at the last frame
  double last_bad_time = 0.0;         // the last time the model RMS was at or above converge_rms
  for (size_t i = 0; i < trajectory.size(); ++i) {
    const int64_t utime = static_cast<int64_t>(i) * frame_period_us;
    const double t = static_cast<double>(i) / scenario.camera_rate;
    const SimulatedFrame frame = simulator.Simulate(utime, trajectory[i], &rng);
    const EstimatorFrameReport report = estimator.ProcessFrame(frame.view);
    if (report.initialized_now) {
      // The ideal-model filter starts from the same pose as the decoupled one.
      ideal.Initialize(estimator.pose_ekf().pose());
      record.rough_model_errors =
          ModelCoordinateErrors(layout, estimator.points_O(), simulator.true_points_O());
      record.rough_pose_errors = PoseVectorErrors(estimator.X_EO(), frame.X_EO_true);
      record.initialized = true;
    } else if (ideal.initialized()) {
      const double dt = 1e-6 * static_cast<double>(utime - last_utime);
      if (scenario.estimator.pose_ekf.ego_motion) {
        ideal.PredictWithEgoMotion(dt, frame.view.X_BE.inverse() * last_X_BE);
      } else {
        ideal.Predict(dt);
      }
      ideal.Update(frame.view.uv_px, frame.view.found, simulator.true_points_O());
    }
    last_utime = utime;
    last_X_BE = frame.view.X_BE;
    if (!estimator.initialized()) {
      record.model_errors.push_back(Eigen::VectorXd::Constant(layout.num_free(), std::nan("")));
      last_bad_time = t;
      continue;
    }
    const Eigen::VectorXd errors =
        ModelCoordinateErrors(layout, estimator.points_O(), simulator.true_points_O());
    record.model_errors.push_back(errors);
    if (RootMeanSquare(errors) >= scenario.evaluation.converge_rms) last_bad_time = t;
    if (t >= scenario.evaluation.pose_error_after) {
      dekf_errors.Add(PoseVectorErrors(estimator.X_EO(), frame.X_EO_true));
      ideal_errors.Add(PoseVectorErrors(ideal.X_EO(), frame.X_EO_true));
    }
  }
  const double final_rms = RootMeanSquare(record.model_errors.back());
  const double end_time = static_cast<double>(trajectory.size() - 1) / scenario.camera_rate;
  // Converged from the first frame after the last one at or above the threshold.
  if (record.initialized && last_bad_time < end_time) {
    record.time_to_converge = last_bad_time + 1.0 / scenario.camera_rate;
  }
  record.converged = std::isfinite(record.time_to_converge) &&
                     record.time_to_converge <= scenario.evaluation.converge_within &&
                     final_rms < scenario.evaluation.final_rms;
  record.dekf_pose_errors = dekf_errors.Mean();
  record.ideal_pose_errors = ideal_errors.Mean();
  return record;
}

}  // namespace

ExperimentResults RunDecoupledEkfExperiment(const Scenario& scenario,
                                            const ProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  const ViewSimulator simulator(scenario);
  const std::vector<JointVector> trajectory = simulator.PlanEllipse();
  const TargetLayout& layout = simulator.layout();

  ExperimentResults results;
  results.scenario = scenario.name;
  results.description = scenario.description;
  results.trials = scenario.trials;
  results.seed = scenario.seed;
  results.coordinate_names = layout.CoordinateNames();
  results.converge_rms = scenario.evaluation.converge_rms;
  results.converge_within = scenario.evaluation.converge_within;
  results.final_rms = scenario.evaluation.final_rms;
  results.pose_error_after = scenario.evaluation.pose_error_after;
  MethodTrials rough("rough"), dekf("dekf"), ideal("ideal_model");
  ideal.has_model = false;
  // Model errors per frame over trials, for the history.
  std::vector<std::vector<Eigen::VectorXd>> per_frame(trajectory.size());
  for (int trial = 0; trial < scenario.trials; ++trial) {
    const TrialRecord record =
        RunTrial(scenario, simulator, trajectory, scenario.seed + static_cast<uint64_t>(trial));
    if (!record.initialized) {
      ++rough.failures, ++dekf.failures, ++ideal.failures;
    } else {
      rough.model_errors.push_back(record.rough_model_errors);
      rough.pose_errors.push_back(record.rough_pose_errors);
      dekf.model_errors.push_back(record.model_errors.back());
      dekf.pose_errors.push_back(record.dekf_pose_errors);
      dekf.time_to_converge.push_back(record.time_to_converge);
      dekf.converged.push_back(record.converged);
      ideal.model_errors.push_back(Eigen::VectorXd::Zero(layout.num_free()));
      ideal.pose_errors.push_back(record.ideal_pose_errors);
      for (size_t i = 0; i < trajectory.size(); ++i) {
        per_frame[i].push_back(record.model_errors[i]);
      }
    }
    if (progress) progress(trial + 1, scenario.trials);
  }
  results.methods = {rough, dekf, ideal};

  // History at each model update time (every N frames) and at the first frame.
  const int interval = scenario.estimator.model_update_interval;
  for (size_t i = 0; i < trajectory.size(); i += static_cast<size_t>(interval)) {
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(layout.num_free());
    std::vector<double> rms;
    int count = 0;
    for (const Eigen::VectorXd& errors : per_frame[i]) {
      if (!errors.allFinite()) continue;
      sum += errors;
      rms.push_back(RootMeanSquare(errors));
      ++count;
    }
    if (count == 0) continue;
    const SampleStatistics stats = Summarize(rms);
    results.history.times.push_back(static_cast<double>(i) / scenario.camera_rate);
    results.history.mean_errors.push_back(sum / count);
    results.history.mean_rms.push_back(stats.mean);
    results.history.p95_rms.push_back(stats.p95);
  }
  // The physical limit for this trajectory: the Cramér-Rao bound over every image, and over
  // the views the paper's model EKF consumes.
  std::vector<Pose> all_views, consumed_views;
  for (size_t i = 0; i < trajectory.size(); ++i) {
    const Pose X_BC = simulator.arm().ForwardKinematics(trajectory[i]) * scenario.camera.X_EC;
    all_views.push_back(X_BC);
    if (i % static_cast<size_t>(interval) == 0) consumed_views.push_back(X_BC);
  }
  try {
    results.crlb_std_all_images =
        ModelCramerRaoBound(simulator.camera(), layout, simulator.true_points_O(), scenario.X_BO,
                            all_views, scenario.pixel_noise_std)
            .model_std;
    results.crlb_std_consumed_views =
        ModelCramerRaoBound(simulator.camera(), layout, simulator.true_points_O(), scenario.X_BO,
                            consumed_views, scenario.pixel_noise_std)
            .model_std;
  } catch (const std::exception&) {
    // Noise-free runs (pixel std 0) and degenerate trajectories have no finite bound.
    results.crlb_std_all_images.resize(0);
    results.crlb_std_consumed_views.resize(0);
  }
  results.simulated_seconds = scenario.trials * scenario.duration;
  results.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return results;
}

}  // namespace pbvs
