#include "experiment/dekf_experiment.h"

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>

#include "analysis/bundle_adjustment.h"
#include "analysis/cramer_rao.h"
#include "metrics/error_metrics.h"
#include "experiment/estimator_trial.h"
#include "experiment/view_simulator.h"

namespace pbvs {
namespace {

// The Cramér-Rao bound's std over `frames` (all frames if empty), or an empty vector where
// the bound does not exist (noise-free runs, degenerate view sets).
Eigen::VectorXd BoundStd(const Scenario& scenario, const ViewSimulator& simulator,
                         const TrialRecord& trial, const std::vector<int>& frames) {
  std::vector<Pose> X_BC;
  if (frames.empty()) {
    X_BC = trial.X_BC_true;
  } else {
    for (int i : frames) X_BC.push_back(trial.X_BC_true[static_cast<size_t>(i)]);
  }
  try {
    return ModelCramerRaoBound(simulator.camera(), simulator.layout(), simulator.true_points_O(),
                               scenario.X_BO, X_BC, scenario.pixel_noise_std)
        .model_std;
  } catch (const std::exception&) {
    return Eigen::VectorXd();
  }
}

// The batch bundle adjustment of one trial over `frames` (every frame if empty), started
// where the primary estimator started. A run that does not converge, or throws, counts as a
// failure of the method and as diverged.
void AddBundleAdjustment(const Scenario& scenario, const ViewSimulator& simulator,
                         const TrialRecord& trial, const std::vector<int>& frames,
                         MethodTrials* method) {
  if (!trial.has_start) {
    ++method->failures;
    return;
  }
  std::vector<View> views;
  if (frames.empty()) {
    views = trial.views;
  } else {
    for (int i : frames) views.push_back(trial.views[static_cast<size_t>(i)]);
  }
  const TargetLayout& layout = simulator.layout();
  const auto start = std::chrono::steady_clock::now();
  try {
    const BundleAdjustmentResult ba =
        AdjustBundle(simulator.camera(), layout, scenario.camera.X_EC, views, trial.start_points_O,
                     trial.start_X_BO, scenario.pixel_noise_std);
    const Eigen::VectorXd truth = layout.ModelVectorFromPoints(simulator.true_points_O());
    const Eigen::VectorXd e = ba.beta_O - truth;
    method->model_errors.push_back(e.cwiseAbs());
    method->diverged.push_back(!ba.converged);
    if (!ba.converged) method->divergence_reasons.push_back(ba.termination);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(ba.model_covariance);
    method->nees.push_back(ldlt.info() == Eigen::Success ? e.dot(ldlt.solve(e)) : std::nan(""));
  } catch (const std::exception& error) {
    ++method->failures;
    method->diverged.push_back(true);
    method->divergence_reasons.push_back(std::string("threw: ") + error.what());
  }
  method->seconds_per_frame.push_back(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
      static_cast<double>(views.size()));
}

// The start's row: how the primary estimator started ("rough", "midpoint", ...).
std::string StartName(const Scenario& scenario, int primary) {
  if (scenario.start.method != StartMethod::kEstimatorConfig || primary < 0) {
    return ToString(scenario.start.method);
  }
  return scenario.estimators[static_cast<size_t>(primary)].options.initialization ==
                 InitializationMethod::kRough
             ? "rough"
             : "midpoint";
}

void AddTrial(const EstimatorTrialRecord& record, MethodTrials* method) {
  if (!record.initialized) {
    ++method->failures;
    method->diverged.push_back(true);
    method->divergence_reasons.push_back(record.divergence_reason);
    return;
  }
  method->model_errors.push_back(record.final_model_errors);
  method->pose_errors.push_back(record.pose_errors);
  method->time_to_converge.push_back(record.time_to_converge);
  method->converged.push_back(record.converged);
  method->diverged.push_back(record.diverged);
  if (record.diverged) method->divergence_reasons.push_back(record.divergence_reason);
  method->nees.push_back(record.final_nees);
  method->mean_nis_per_dof.push_back(record.mean_nis_per_dof);
  method->seconds_per_frame.push_back(record.seconds_per_frame);
}

}  // namespace

ExperimentResults RunDecoupledEkfExperiment(const Scenario& scenario,
                                            const ProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  const ViewSimulator simulator(scenario);
  const std::vector<JointVector> trajectory = simulator.PlanEllipse();
  const TargetLayout& layout = simulator.layout();
  const int primary = PrimaryEstimatorIndex(scenario);

  ExperimentResults results = ResultsFor(scenario, layout);
  results.converge_rms = scenario.evaluation.converge_rms;
  results.converge_within = scenario.evaluation.converge_within;
  results.final_rms = scenario.evaluation.final_rms;
  results.pose_error_after = scenario.evaluation.pose_error_after;
  if (primary >= 0) results.primary = scenario.estimators[static_cast<size_t>(primary)].name;

  MethodTrials start_method(StartName(scenario, primary));
  std::vector<MethodTrials> methods;
  for (const ScenarioEstimator& e : scenario.estimators) {
    methods.emplace_back(e.name);
    methods.back().has_model = e.method != EstimatorMethod::kIdealModel;
  }
  MethodTrials ba_consumed(kBundleAdjustmentConsumedViews), ba_all(kBundleAdjustmentAllImages);
  ba_consumed.offline = ba_all.offline = true;
  // Per estimator, per history sample: the squared model RMS of each trial.
  std::vector<std::vector<std::vector<double>>> history_squares(methods.size());
  // The primary's per-coordinate errors every N frames, for results.history.
  std::vector<std::vector<Eigen::VectorXd>> update_errors;
  for (int trial_index = 0; trial_index < scenario.trials; ++trial_index) {
    const TrialRecord trial = RunEstimatorTrial(scenario, simulator, trajectory,
                                                scenario.seed + static_cast<uint64_t>(trial_index));
    if (trial_index == 0) {
      results.crlb_std_all_images = BoundStd(scenario, simulator, trial, {});
      for (size_t k = 0; k < methods.size(); ++k) {
        methods[k].consumed_frames = trial.estimators[k].consumed_frames;
        if (!methods[k].consumed_frames.empty()) {
          methods[k].crlb_std_consumed =
              BoundStd(scenario, simulator, trial, methods[k].consumed_frames);
        }
      }
      if (primary >= 0) {
        results.crlb_std_consumed_views = methods[static_cast<size_t>(primary)].crlb_std_consumed;
        if (results.crlb_std_all_images.size() == 0) results.crlb_std_consumed_views.resize(0);
      }
    }
    if (scenario.bundle_adjustment_consumed && primary >= 0) {
      const std::vector<int>& frames =
          trial.estimators[static_cast<size_t>(primary)].consumed_frames;
      if (frames.empty()) {
        ++ba_consumed.failures;  // the primary never updated its model: nothing to adjust
      } else {
        AddBundleAdjustment(scenario, simulator, trial, frames, &ba_consumed);
      }
    }
    if (scenario.bundle_adjustment_all) {
      AddBundleAdjustment(scenario, simulator, trial, {}, &ba_all);
    }
    for (size_t k = 0; k < methods.size(); ++k) {
      const EstimatorTrialRecord& record = trial.estimators[k];
      AddTrial(record, &methods[k]);
      auto& squares = history_squares[k];
      if (squares.size() < record.history_rms.size()) squares.resize(record.history_rms.size());
      for (size_t s = 0; s < record.history_rms.size(); ++s) {
        squares[s].push_back(record.history_rms[s] * record.history_rms[s]);
      }
    }
    if (primary >= 0) {
      const EstimatorTrialRecord& record = trial.estimators[static_cast<size_t>(primary)];
      if (record.initialized) {
        start_method.model_errors.push_back(record.start_model_errors);
        start_method.pose_errors.push_back(record.start_pose_errors);
        if (update_errors.size() < record.update_errors.size()) {
          update_errors.resize(record.update_errors.size());
        }
        for (size_t s = 0; s < record.update_errors.size(); ++s) {
          update_errors[s].push_back(record.update_errors[s]);
        }
      } else {
        ++start_method.failures;
      }
    }
    if (progress) progress(trial_index + 1, scenario.trials);
  }
  const double history_dt =
      std::max(1, static_cast<int>(
                      std::lround(scenario.evaluation.history_interval * scenario.camera_rate))) /
      scenario.camera_rate;
  for (size_t k = 0; k < methods.size(); ++k) {
    for (size_t s = 0; s < history_squares[k].size(); ++s) {
      const SampleStatistics squares = Summarize(history_squares[k][s]);
      if (squares.count == 0) continue;
      methods[k].history_times.push_back(static_cast<double>(s) * history_dt);
      methods[k].history_rmse.push_back(std::sqrt(squares.mean));
    }
  }
  if (primary >= 0) {
    results.methods.push_back(start_method);
    // The primary's history at each of its model update times (every N frames).
    const double update_dt =
        scenario.estimators[static_cast<size_t>(primary)].options.model_update_interval /
        scenario.camera_rate;
    for (size_t s = 0; s < update_errors.size(); ++s) {
      Eigen::VectorXd sum = Eigen::VectorXd::Zero(layout.num_free());
      std::vector<double> rms;
      for (const Eigen::VectorXd& errors : update_errors[s]) {
        if (!errors.allFinite()) continue;
        sum += errors;
        rms.push_back(RootMeanSquare(errors));
      }
      if (rms.empty()) continue;
      const SampleStatistics stats = Summarize(rms);
      results.history.times.push_back(static_cast<double>(s) * update_dt);
      results.history.mean_errors.push_back(sum / static_cast<double>(rms.size()));
      results.history.mean_rms.push_back(stats.mean);
      results.history.p95_rms.push_back(stats.p95);
    }
  }
  for (MethodTrials& m : methods) results.methods.push_back(std::move(m));
  if (scenario.bundle_adjustment_consumed && primary >= 0) {
    ba_consumed.consumed_frames = results.methods[static_cast<size_t>(primary) + 1].consumed_frames;
    ba_consumed.crlb_std_consumed = results.crlb_std_consumed_views;
    results.methods.push_back(std::move(ba_consumed));
  }
  if (scenario.bundle_adjustment_all) {
    for (int i = 0; i < static_cast<int>(trajectory.size()); ++i)
      ba_all.consumed_frames.push_back(i);
    ba_all.crlb_std_consumed = results.crlb_std_all_images;
    results.methods.push_back(std::move(ba_all));
  }
  results.num_frames = static_cast<int>(trajectory.size());
  results.simulated_seconds = scenario.trials * scenario.duration;
  results.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return results;
}

}  // namespace pbvs
