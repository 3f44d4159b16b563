#include "experiment/scene_study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "analysis/bundle_adjustment.h"
#include "metrics/error_metrics.h"
#include "experiment/estimator_trial.h"
#include "metrics/json_format.h"
#include "experiment/scene_distribution.h"
#include "experiment/view_simulator.h"
#include "geometry/chi_square.h"

namespace pbvs {
namespace {

constexpr double kZ975 = 1.959963984540054;  // the standard normal's 97.5 % quantile
constexpr double kInf = std::numeric_limits<double>::infinity();


int IdealIndex(const Scenario& scenario) {
  for (size_t i = 0; i < scenario.estimators.size(); ++i) {
    if (scenario.estimators[i].method == EstimatorMethod::kIdealModel) return static_cast<int>(i);
  }
  return -1;
}

// The bundle adjustment over every image, its RMS error and the consistency diagnostics
// of SceneRecord (NaN where it did not converge or there is nothing to compare).
void CompareWithBundleAdjustment(const Scenario& scene, const ViewSimulator& simulator,
                                 const TrialRecord& trial, const EstimatorTrialRecord& primary,
                                 double early_time, SceneRecord* record) {
  if (!trial.has_start) return;
  const Eigen::VectorXd truth =
      simulator.layout().ModelVectorFromPoints(simulator.true_points_O());
  const size_t early_views = std::min(
      trial.views.size(), static_cast<size_t>(std::floor(early_time * scene.camera_rate)) + 1);
  try {
    const std::vector<View> early(trial.views.begin(),
                                  trial.views.begin() + static_cast<std::ptrdiff_t>(early_views));
    const BundleAdjustmentResult ba_early =
        AdjustBundle(simulator.camera(), simulator.layout(), scene.camera.X_EC, early,
                     trial.start_points_O, trial.start_X_BO,
                     std::max(scene.pixel_noise_std, 1e-3));
    if (ba_early.converged) record->ba_early_rmse = RootMeanSquare(ba_early.beta_O - truth);
  } catch (const std::exception&) {
    // Too few views or degenerate by then: no early figure.
  }
  BundleAdjustmentResult ba;
  try {
    ba = AdjustBundle(simulator.camera(), simulator.layout(), scene.camera.X_EC, trial.views,
                      trial.start_points_O, trial.start_X_BO,
                      std::max(scene.pixel_noise_std, 1e-3));
  } catch (const std::exception&) {
    return;
  }
  if (!ba.converged) return;
  const Eigen::VectorXd e_ba = ba.beta_O - truth;
  record->ba_rmse = RootMeanSquare(e_ba);
  if (scene.pixel_noise_std <= 0.0) return;  // C is then a stand-in, not a covariance
  const Eigen::LDLT<Eigen::MatrixXd> C(ba.model_covariance);
  if (C.info() != Eigen::Success || !C.isPositive()) return;
  const double dof = static_cast<double>(e_ba.size());
  record->ba_nees_per_dof = e_ba.dot(C.solve(e_ba)) / dof;
  const Eigen::MatrixXd& P = primary.final_model_covariance;
  const Eigen::VectorXd& e = primary.final_model_error;
  if (e.size() != e_ba.size() || !e.allFinite()) return;
  record->error_under_ba_per_dof = e.dot(C.solve(e)) / dof;
  if (P.rows() != e.size() || P.cols() != e.size()) return;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ratio(
      P, ba.model_covariance, Eigen::EigenvaluesOnly);
  if (ratio.info() != Eigen::Success || ratio.eigenvalues().minCoeff() <= 0.0) return;
  record->covariance_to_ba = std::exp(ratio.eigenvalues().array().log().mean());
}

SceneRecord RunScene(const Scenario& scenario, uint64_t seed, double early_time) {
  SceneRecord record;
  record.seed = seed;
  DrawnScene scene;
  try {
    scene = DrawScene(scenario, *scenario.scene_distribution, seed);
  } catch (const std::runtime_error& e) {
    record.diverged = true;
    record.divergence_reason = e.what();
    return record;
  }
  const Scenario& s = scene.scenario;
  record.description = scene.Describe();
  record.family = ToString(scene.family);
  record.features = static_cast<int>(s.target.labels.size());
  record.dof = 3 * record.features - 6;
  const ViewSimulator simulator(s);
  const TrialRecord trial = RunEstimatorTrial(s, simulator, scene.q_true, seed, &scene.q_encoder);
  const EstimatorTrialRecord& primary =
      trial.estimators[static_cast<size_t>(PrimaryEstimatorIndex(s))];
  const EstimatorTrialRecord& ideal = trial.estimators[static_cast<size_t>(IdealIndex(s))];
  record.rmse = primary.final_model_errors.size() > 0 ? RootMeanSquare(primary.final_model_errors)
                                                      : std::nan("");
  CompareWithBundleAdjustment(s, simulator, trial, primary, early_time, &record);
  record.ratio = record.rmse / record.ba_rmse;
  record.nees = primary.final_nees;
  record.nees_in_band = std::isfinite(record.nees) &&
                        record.nees >= ChiSquareQuantile(record.dof, -kZ975) &&
                        record.nees <= ChiSquareQuantile(record.dof, kZ975);
  record.time_to_1mm = primary.time_to_converge;
  const double history_dt =
      std::max(1, static_cast<int>(std::lround(s.evaluation.history_interval * s.camera_rate))) /
      s.camera_rate;
  double worst = 0.0;
  for (size_t k = 0; k < primary.history_rms.size(); ++k) {
    if (static_cast<double>(k) * history_dt < early_time) continue;
    const double rms = primary.history_rms[k];
    worst = std::isfinite(rms) ? std::max(worst, rms) : kInf;
  }
  record.worst_after = worst;
  record.pose_error = primary.pose_errors;
  record.ideal_pose_error = ideal.pose_errors;
  record.seconds_per_frame = primary.seconds_per_frame;
  record.mean_nis_per_dof = primary.mean_nis_per_dof;
  record.loss_ratio = primary.loss_rms_after / primary.loss_rms_before;
  record.loss_lost_after = primary.loss_lost_after;
  record.loss_reacquired_after = primary.loss_reacquired_after;
  record.diverged = primary.diverged;
  record.divergence_reason = primary.divergence_reason;
  return record;
}

struct Spread {
  double median = std::nan(""), p95 = std::nan(""), worst = std::nan("");
  int count = 0;
};

// Median, p95 and largest of `values`; NaN entries are left out, +inf kept (never).
Spread SpreadOf(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
               values.end());
  Spread s;
  s.count = static_cast<int>(values.size());
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  const auto at = [&](double q) {
    const size_t i = static_cast<size_t>(std::ceil(q * static_cast<double>(values.size()))) - 1;
    return values[std::min(i, values.size() - 1)];
  };
  s.median = values.size() % 2 == 1
                 ? values[values.size() / 2]
                 : 0.5 * (values[values.size() / 2 - 1] + values[values.size() / 2]);
  s.p95 = at(0.95);
  s.worst = values.back();
  return s;
}

template <typename F>
std::vector<double> Column(const SceneStudyResults& r, F f) {
  std::vector<double> out;
  for (const SceneRecord& s : r.scenes) out.push_back(f(s));
  return out;
}

struct Summary {
  int scenes = 0, drawn = 0, diverged = 0;
  Spread rmse_mm, ba_mm, ratio, nees_per_dof, time_to_1mm, worst_after_mm, frame_us;
  Spread pose_ratio[6];
  double nees_in_band_share = 0.0;
  double mean_nees_per_dof = std::nan("");
  double mean_nees_lower = std::nan(""), mean_nees_upper = std::nan("");
  double early_share = 0.0;   // below converge_rms within early_time
  // Of the scenes whose bundle adjustment over the first early_time s is below converge_rms:
  // how many, and the share of them where the filter is below it within early_time too.
  int early_possible = 0;
  double early_share_possible = std::nan("");
  double bounded_share = 0.0; // worst_after below 5 mm
  // The feature loss: after/before ratio, times to LOST and back to TRACKING, and the shares
  // of scenes with the ratio <= 1.2 and LOST within lost_timeout (of the drawn scenes).
  Spread loss_ratio, loss_lost_after, loss_reacquired_after;
  double loss_kept_share = std::nan(""), lost_in_time_share = std::nan("");
};

Summary Summarise(const SceneStudyResults& r) {
  Summary m;
  m.scenes = static_cast<int>(r.scenes.size());
  double nees_sum = 0.0;
  int dof_sum = 0;
  int in_band = 0, early = 0, bounded = 0, early_of_possible = 0;
  for (const SceneRecord& s : r.scenes) {
    if (s.dof > 0) ++m.drawn;
    if (s.diverged) ++m.diverged;
    if (s.nees_in_band) ++in_band;
    if (std::isfinite(s.nees)) {
      nees_sum += s.nees;
      dof_sum += s.dof;
    }
    const bool early_here = std::isfinite(s.time_to_1mm) && s.time_to_1mm <= r.early_time;
    if (early_here) ++early;
    if (s.ba_early_rmse < r.converge_rms) {
      ++m.early_possible;
      if (early_here) ++early_of_possible;
    }
    if (std::isfinite(s.worst_after) && s.worst_after < 0.005) ++bounded;
  }
  const double n = std::max(1, m.scenes);
  m.nees_in_band_share = in_band / n;
  m.early_share = early / n;
  if (m.early_possible > 0) {
    m.early_share_possible = static_cast<double>(early_of_possible) / m.early_possible;
  }
  m.bounded_share = bounded / n;
  if (r.loss.active()) {
    int kept = 0, in_time = 0;
    // One camera frame of slack: the status is judged on frames.
    const double lost_due = r.lost_timeout + 1.0 / r.camera_rate + 1e-9;
    for (const SceneRecord& s : r.scenes) {
      if (s.loss_ratio <= 1.2) ++kept;
      if (s.loss_lost_after <= lost_due) ++in_time;
    }
    m.loss_kept_share = kept / n;
    m.lost_in_time_share = in_time / n;
    m.loss_ratio = SpreadOf(Column(r, [](const SceneRecord& s) { return s.loss_ratio; }));
    m.loss_lost_after = SpreadOf(Column(r, [](const SceneRecord& s) {
      return s.dof == 0 ? std::nan("") : std::isnan(s.loss_lost_after) ? kInf : s.loss_lost_after;
    }));
    m.loss_reacquired_after = SpreadOf(Column(r, [](const SceneRecord& s) {
      return s.dof == 0 ? std::nan("")
                        : std::isnan(s.loss_reacquired_after) ? kInf : s.loss_reacquired_after;
    }));
  }
  if (dof_sum > 0) {
    m.mean_nees_per_dof = nees_sum / dof_sum;
    m.mean_nees_lower = ChiSquareQuantile(dof_sum, -kZ975) / dof_sum;
    m.mean_nees_upper = ChiSquareQuantile(dof_sum, kZ975) / dof_sum;
  }
  m.rmse_mm = SpreadOf(Column(r, [](const SceneRecord& s) { return 1e3 * s.rmse; }));
  m.ba_mm = SpreadOf(Column(r, [](const SceneRecord& s) { return 1e3 * s.ba_rmse; }));
  m.ratio = SpreadOf(Column(r, [](const SceneRecord& s) { return s.ratio; }));
  m.nees_per_dof = SpreadOf(Column(r, [](const SceneRecord& s) {
    return s.dof > 0 ? s.nees / s.dof : std::nan("");
  }));
  m.time_to_1mm = SpreadOf(Column(r, [](const SceneRecord& s) {
    return s.dof == 0 ? std::nan("") : std::isfinite(s.time_to_1mm) ? s.time_to_1mm : kInf;
  }));
  m.worst_after_mm = SpreadOf(Column(r, [](const SceneRecord& s) { return 1e3 * s.worst_after; }));
  m.frame_us = SpreadOf(Column(r, [](const SceneRecord& s) {
    return s.dof > 0 ? 1e6 * s.seconds_per_frame : std::nan("");
  }));
  for (int a = 0; a < 6; ++a) {
    m.pose_ratio[a] = SpreadOf(Column(r, [a](const SceneRecord& s) {
      return s.pose_error[a] / s.ideal_pose_error[a];
    }));
  }
  return m;
}

const char* const kAxes[6] = {"X", "Y", "Z", "phi", "theta", "psi"};

std::string Number(double v, int precision = 3) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return "never";
  std::ostringstream out;
  out << std::setprecision(precision) << v;
  return out.str();
}

std::string Mark(bool ok) { return ok ? "yes" : "**no**"; }

}  // namespace

SceneStudyResults RunSceneStudy(const Scenario& scenario, const SceneProgress& progress) {
  if (!scenario.scene_distribution) {
    throw std::invalid_argument(scenario.file + ": expected a scene_distribution block, received none");
  }
  if (PrimaryEstimatorIndex(scenario) < 0 || IdealIndex(scenario) < 0) {
    throw std::invalid_argument(scenario.file +
                                ": the scene study expected a dekf and an ideal_model estimator");
  }
  const auto start = std::chrono::steady_clock::now();
  SceneStudyResults results;
  results.scenario = scenario.name;
  results.description = scenario.description;
  results.primary = scenario.estimators[static_cast<size_t>(PrimaryEstimatorIndex(scenario))].name;
  results.pixel_noise_std = scenario.pixel_noise_std;
  results.duration = scenario.duration;
  results.converge_rms = scenario.evaluation.converge_rms;
  results.loss = scenario.loss;
  results.camera_rate = scenario.camera_rate;
  results.lost_timeout =
      scenario.estimators[static_cast<size_t>(PrimaryEstimatorIndex(scenario))].options.lost_timeout;
  results.seed = scenario.seed;
  // Every estimator is told the pixel noise the scenes have (as a user sets pixel_std to
  // the camera's): NEES then measures the filter's consistency, not a mismatched config.
  Scenario told = scenario;
  if (told.pixel_noise_std > 0.0) {
    for (ScenarioEstimator& e : told.estimators) e.options.pose_ekf.pixel_std = told.pixel_noise_std;
  }
  for (int i = 0; i < scenario.trials; ++i) {
    results.scenes.push_back(
        RunScene(told, scenario.seed + static_cast<uint64_t>(i), results.early_time));
    if (progress) progress(i + 1, scenario.trials, results.scenes.back());
  }
  results.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return results;
}

void WriteSceneStudyMarkdown(const SceneStudyResults& r, std::ostream& out) {
  const Summary m = Summarise(r);
  out << "## " << r.scenario << ": " << m.scenes << " random scenes at " << r.pixel_noise_std
      << " px\n\n"
      << r.description << "\n\n"
      << "Estimator `" << r.primary << "`, " << r.duration << " s per scene, seeds " << r.seed
      << ".." << r.seed + static_cast<uint64_t>(std::max(0, m.scenes - 1)) << "; " << m.drawn
      << " scenes drawn, " << m.diverged << " diverged; " << Number(r.wall_seconds, 4)
      << " s wall.\n\n"
      << "| figure | median | p95 | worst | target | met |\n|---|---|---|---|---|---|\n";
  const auto row = [&](const std::string& name, const Spread& s, const std::string& target,
                       const std::string& met) {
    out << "| " << name << " | " << Number(s.median) << " | " << Number(s.p95) << " | "
        << Number(s.worst) << " | " << target << " | " << met << " |\n";
  };
  row("final model RMSE (mm)", m.rmse_mm, "", "");
  row("bundle adjustment over all images (mm)", m.ba_mm, "", "");
  row("ratio to the bundle adjustment", m.ratio, "median <= 1.3, p95 <= 2",
      Mark(m.ratio.median <= 1.3 && m.ratio.p95 <= 2.0));
  row("NEES / dof", m.nees_per_dof, "", "");
  row("time to 1 mm (s)", m.time_to_1mm, "<= " + Number(r.early_time) + " s in >= 99 %", "");
  row("worst model RMSE after " + Number(r.early_time) + " s (mm)", m.worst_after_mm, "< 5 always",
      Mark(m.bounded_share >= 1.0));
  for (int a = 0; a < 6; ++a) {
    row(std::string("pose error / ideal-model filter, ") + kAxes[a], m.pose_ratio[a],
        "median <= 1.1", Mark(m.pose_ratio[a].median <= 1.1));
  }
  row("estimator frame (us)", m.frame_us, "", "");
  if (r.loss.active()) {
    const std::string back = Number(r.loss.judge_after) + " s after the features' return";
    row("model error " + back + " / before the " + Number(r.loss.duration) + " s loss",
        m.loss_ratio, "<= 1.2", Mark(m.loss_kept_share >= 1.0));
    row("time from the loss to LOST (s)", m.loss_lost_after,
        "<= lost_timeout " + Number(r.lost_timeout) + " s", Mark(m.lost_in_time_share >= 1.0));
    row("time from the return to TRACKING (s)", m.loss_reacquired_after, "", "");
  }
  out << "\n| share of scenes | measured | target | met |\n|---|---|---|---|\n"
      << "| NEES inside its 95 % band | " << Number(100 * m.nees_in_band_share) << " % | >= 90 % | "
      << Mark(m.nees_in_band_share >= 0.9) << " |\n"
      << "| below 1 mm within " << Number(r.early_time) << " s | " << Number(100 * m.early_share)
      << " % | >= 99 % | " << Mark(m.early_share >= 0.99) << " |\n"
      << "| ... of the " << m.early_possible << " where the bundle adjustment over the first "
      << Number(r.early_time) << " s is below 1 mm | " << Number(100 * m.early_share_possible)
      << " % | | |\n"
      << "| below 5 mm after " << Number(r.early_time) << " s | " << Number(100 * m.bounded_share)
      << " % | 100 % | " << Mark(m.bounded_share >= 1.0) << " |\n"
      << "\nMean NEES / dof over the scenes " << Number(m.mean_nees_per_dof) << ", its 95 % band ["
      << Number(m.mean_nees_lower) << ", " << Number(m.mean_nees_upper) << "]: "
      << Mark(m.mean_nees_per_dof >= m.mean_nees_lower && m.mean_nees_per_dof <= m.mean_nees_upper)
      << ".\n\n";
}

void WriteSceneStudyCsv(const SceneStudyResults& r, std::ostream& out) {
  out << "seed,family,features,rmse_mm,ba_rmse_mm,ratio,nees,dof,nees_in_band,time_to_1mm_s,"
         "worst_after_mm,pose_ratio_X,pose_ratio_Y,pose_ratio_Z,pose_ratio_phi,pose_ratio_theta,"
         "pose_ratio_psi,frame_us,model_nis_per_dof,ba_early_rmse_mm,ba_nees_per_dof,covariance_to_ba,"
         "error_under_ba_per_dof,loss_ratio,loss_lost_after_s,loss_reacquired_after_s,diverged,"
         "description\n";
  out << std::setprecision(6);
  for (const SceneRecord& s : r.scenes) {
    out << s.seed << "," << s.family << "," << s.features << "," << 1e3 * s.rmse << ","
        << 1e3 * s.ba_rmse << "," << s.ratio << "," << s.nees << "," << s.dof << ","
        << (s.nees_in_band ? 1 : 0) << "," << s.time_to_1mm << "," << 1e3 * s.worst_after;
    for (int a = 0; a < 6; ++a) out << "," << s.pose_error[a] / s.ideal_pose_error[a];
    std::string description = s.diverged && s.dof == 0 ? s.divergence_reason : s.description;
    std::replace(description.begin(), description.end(), '"', '\'');
    out << "," << 1e6 * s.seconds_per_frame << "," << s.mean_nis_per_dof << ","
        << 1e3 * s.ba_early_rmse << "," << s.ba_nees_per_dof << "," << s.covariance_to_ba << ","
        << s.error_under_ba_per_dof << "," << s.loss_ratio << "," << s.loss_lost_after << "," << s.loss_reacquired_after
        << "," << (s.diverged ? 1 : 0) << ",\"" << description
        << "\"\n";
  }
}

void WriteSceneStudyJson(const SceneStudyResults& r, std::ostream& out) {
  const Summary m = Summarise(r);
  const auto spread = [&](const Spread& s) {
    return "{\"median\": " + Json(s.median) + ", \"p95\": " + Json(s.p95) +
           ", \"worst\": " + Json(s.worst) + "}";
  };
  out << "{\n  \"scenario\": " << JsonString(r.scenario) << ",\n  \"estimator\": "
      << JsonString(r.primary) << ",\n  \"pixel_noise_std\": " << Json(r.pixel_noise_std)
      << ",\n  \"scenes\": " << m.scenes << ",\n  \"diverged\": " << m.diverged
      << ",\n  \"rmse_mm\": " << spread(m.rmse_mm) << ",\n  \"ba_rmse_mm\": " << spread(m.ba_mm)
      << ",\n  \"ratio_to_ba\": " << spread(m.ratio)
      << ",\n  \"nees_per_dof\": " << spread(m.nees_per_dof)
      << ",\n  \"mean_nees_per_dof\": " << Json(m.mean_nees_per_dof)
      << ",\n  \"mean_nees_band\": [" << Json(m.mean_nees_lower) << ", "
      << Json(m.mean_nees_upper) << "]"
      << ",\n  \"nees_in_band_share\": " << Json(m.nees_in_band_share)
      << ",\n  \"below_1mm_early_share\": " << Json(m.early_share)
      << ",\n  \"early_ba_below_1mm_scenes\": " << m.early_possible
      << ",\n  \"below_1mm_early_share_where_ba_is\": " << Json(m.early_share_possible)
      << ",\n  \"below_5mm_after_early_share\": " << Json(m.bounded_share)
      << ",\n  \"loss_ratio\": " << spread(m.loss_ratio)
      << ",\n  \"loss_kept_share\": " << Json(m.loss_kept_share)
      << ",\n  \"lost_within_timeout_share\": " << Json(m.lost_in_time_share)
      << ",\n  \"loss_reacquired_after_s\": " << spread(m.loss_reacquired_after)
      << ",\n  \"time_to_1mm_s\": " << spread(m.time_to_1mm)
      << ",\n  \"worst_after_early_mm\": " << spread(m.worst_after_mm)
      << ",\n  \"frame_us\": " << spread(m.frame_us) << ",\n  \"pose_ratio_to_ideal\": {";
  for (int a = 0; a < 6; ++a) {
    out << (a ? ", " : "") << "\"" << kAxes[a] << "\": " << spread(m.pose_ratio[a]);
  }
  out << "}\n}\n";
}

}  // namespace pbvs
