#include "experiment/report.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "metrics/error_metrics.h"
#include "metrics/json_format.h"

namespace pbvs {
namespace {

constexpr double kMm = 1e3;
constexpr double kDeg = 180.0 / M_PI;
const char* const kPoseKeys[6] = {"x_mm", "y_mm", "z_mm", "phi_deg", "theta_deg", "psi_deg"};
const char* const kPoseHeaders[6] = {"X (mm)",    "Y (mm)",      "Z (mm)",
                                     "phi (deg)", "theta (deg)", "psi (deg)"};

double PoseScale(int axis) { return axis < 3 ? kMm : kDeg; }

std::vector<double> Column(const std::vector<Eigen::VectorXd>& rows, int i, double scale) {
  std::vector<double> column;
  for (const auto& row : rows) column.push_back(scale * row[i]);
  return column;
}
std::vector<double> PoseColumn(const std::vector<PoseVector>& rows, int i) {
  std::vector<double> column;
  for (const auto& row : rows) column.push_back(PoseScale(i) * row[i]);
  return column;
}
std::vector<double> RmsColumn(const std::vector<Eigen::VectorXd>& rows) {
  std::vector<double> column;
  for (const auto& row : rows) column.push_back(kMm * RootMeanSquare(row));
  return column;
}
std::vector<double> MaxColumn(const std::vector<Eigen::VectorXd>& rows) {
  std::vector<double> column;
  for (const auto& row : rows) column.push_back(kMm * row.maxCoeff());
  return column;
}

std::string Fixed(double value, int digits) {
  if (!std::isfinite(value)) return "n/a";
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

// "mean" with a trial count of 1, "mean ± std (p95)" otherwise.
std::string Cell(const std::vector<double>& samples, int digits) {
  const SampleStatistics s = Summarize(samples);
  if (s.count <= 1) return Fixed(s.mean, digits);
  return Fixed(s.mean, digits) + " ± " + Fixed(s.std, digits) + " (" + Fixed(s.p95, digits) + ")";
}

std::string JsonStats(const std::vector<double>& samples) {
  const SampleStatistics s = Summarize(samples);
  return "{\"mean\": " + Json(s.mean) + ", \"std\": " + Json(s.std) + ", \"p95\": " + Json(s.p95) +
         ", \"max\": " + Json(s.max) + ", \"count\": " + std::to_string(s.count) + "}";
}

double FractionTrue(const std::vector<bool>& flags) {
  if (flags.empty()) return std::nan("");
  int count = 0;
  for (const bool flag : flags) count += flag ? 1 : 0;
  return static_cast<double>(count) / flags.size();
}

const MethodTrials* FindMethod(const ExperimentResults& r, const std::string& name) {
  for (const MethodTrials& m : r.methods) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

// The bundle adjustment over the same views as `m` consumed, if it was run.
const MethodTrials* SameViewsBundleAdjustment(const ExperimentResults& r, const MethodTrials& m) {
  if (m.consumed_frames.empty()) return nullptr;
  if (static_cast<int>(m.consumed_frames.size()) == r.num_frames) {
    return FindMethod(r, kBundleAdjustmentAllImages);
  }
  const MethodTrials* primary = FindMethod(r, r.primary);
  if (primary != nullptr && primary->consumed_frames == m.consumed_frames) {
    return FindMethod(r, kBundleAdjustmentConsumedViews);
  }
  return nullptr;
}

std::string Ratio(double numerator, double denominator) {
  return Fixed(numerator / denominator, 2);
}

std::string Percent(const std::vector<bool>& flags) {
  return flags.empty() ? "n/a" : Fixed(100.0 * FractionTrue(flags), 0);
}

// Mean NEES with its 95 % band for a consistent filter.
std::string NeesCell(const MethodTrials& m, int dof) {
  std::vector<double> finite;
  for (double v : m.nees) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  if (finite.empty()) return "n/a";
  const NeesBand band = MeanNeesBand95(dof, static_cast<int>(finite.size()));
  const double mean = Summarize(finite).mean;
  std::ostringstream value;  // a diverged filter's NEES runs to 1e15: no 16-digit cells
  if (mean < 1e4) {
    value << std::fixed << std::setprecision(1) << mean;
  } else {
    value << std::scientific << std::setprecision(1) << mean;
  }
  return value.str() + " [" + Fixed(band.lower, 1) + ", " + Fixed(band.upper, 1) + "]";
}

// Every estimator on one line: final accuracy against the bounds and the batch solution,
// convergence, divergence, consistency, pose and cost.
void WriteSideBySide(const ExperimentResults& r, std::ostream& out) {
  const bool has_bound = r.crlb_std_all_images.size() > 0;
  const double all_bound = has_bound ? RootMeanSquare(r.crlb_std_all_images) : std::nan("");
  const int dof = static_cast<int>(r.coordinate_names.size());
  out << "### Estimators side by side\n\n"
      << "Final model RMSE over trials and coordinates; ratios to the RMS of sqrt(CRLB) over "
         "the views the estimator consumed and over all images, and to the bundle "
         "adjustment's RMSE on the same views; NEES of beta_O at the end, mean over trials "
         "[95 % band of a consistent filter, "
      << dof << " dof]; pose errors mean over t >= " << Fixed(r.pose_error_after, 0)
      << " s.\n\n"
      << "| Estimator | RMSE (mm) | / CRLB own views | / CRLB all images | / BA same views | "
         "converged % | diverged % | NEES | X (mm) | Y (mm) | Z (mm) | phi (deg) | "
         "theta (deg) | psi (deg) | us/frame |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const MethodTrials& m : r.methods) {
    if (m.diverged.empty() && !m.offline) continue;  // the start's row
    const double rmse = RootMeanSquareOverTrials(m.model_errors);
    const MethodTrials* ba = SameViewsBundleAdjustment(r, m);
    out << "| " << m.name << " | " << (m.has_model ? Fixed(kMm * rmse, 3) : "given") << " | "
        << (m.crlb_std_consumed.size() > 0 && m.has_model
                ? Ratio(rmse, RootMeanSquare(m.crlb_std_consumed))
                : "n/a")
        << " | " << (m.has_model && has_bound ? Ratio(rmse, all_bound) : "n/a") << " | "
        << (ba != nullptr && ba != &m ? Ratio(rmse, RootMeanSquareOverTrials(ba->model_errors))
                                      : "n/a")
        << " | " << Percent(m.converged) << " | " << Percent(m.diverged) << " | "
        << (m.has_model ? NeesCell(m, dof) : "n/a") << " |";
    for (int i = 0; i < 6; ++i) {
      out << " "
          << (m.pose_errors.empty() ? "n/a" : Fixed(Summarize(PoseColumn(m.pose_errors, i)).mean, 3))
          << " |";
    }
    out << " " << (m.seconds_per_frame.empty() ? "n/a" : Fixed(1e6 * Summarize(m.seconds_per_frame).mean, 1))
        << " |\n";
  }
  out << "\n";
  for (const MethodTrials& m : r.methods) {
    if (m.divergence_reasons.empty()) continue;
    out << "- " << m.name << " diverged in " << m.divergence_reasons.size() << " trials, e.g.: "
        << m.divergence_reasons.front() << "\n";
  }
}

}  // namespace

void WriteMarkdownReport(const ExperimentResults& r, std::ostream& out) {
  out << "## " << r.scenario << "\n\n";
  if (!r.description.empty()) out << r.description << "\n\n";
  out << r.trials << " trial" << (r.trials == 1 ? "" : "s") << ", seeds " << r.seed << ".."
      << r.seed + r.trials - 1 << ". Absolute errors; "
      << (r.trials > 1 ? "cells are mean ± std (95th percentile) over trials.\n\n" : "\n\n");

  out << "### Model errors (mm)\n\n| Method |";
  for (const auto& name : r.coordinate_names) out << " " << name << " |";
  out << " RMS | max |\n|---|";
  for (size_t i = 0; i < r.coordinate_names.size() + 2; ++i) out << "---|";
  out << "\n";
  for (const MethodTrials& m : r.methods) {
    if (!m.has_model) continue;
    out << "| " << m.name << " |";
    for (size_t i = 0; i < r.coordinate_names.size(); ++i) {
      out << " " << Cell(Column(m.model_errors, static_cast<int>(i), kMm), 2) << " |";
    }
    out << " " << Cell(RmsColumn(m.model_errors), 2) << " | " << Cell(MaxColumn(m.model_errors), 2)
        << " |\n";
  }
  if (r.crlb_std_all_images.size() > 0) {
    const Eigen::VectorXd* bounds[2] = {&r.crlb_std_consumed_views, &r.crlb_std_all_images};
    const char* names[2] = {"sqrt(CRLB), consumed views", "sqrt(CRLB), all images"};
    for (int b = 0; b < 2; ++b) {
      out << "| " << names[b] << " |";
      for (int i = 0; i < bounds[b]->size(); ++i)
        out << " " << Fixed(kMm * (*bounds[b])[i], 3) << " |";
      out << " " << Fixed(kMm * RootMeanSquare(*bounds[b]), 3) << " | |\n";
    }
  }
  out << "\n### Pose errors" << (r.history.times.empty() ? "" : " (mean over t >= ")
      << (r.history.times.empty() ? "" : Fixed(r.pose_error_after, 0) + " s)") << "\n\n| Method |";
  for (const char* header : kPoseHeaders) out << " " << header << " |";
  out << "\n|---|---|---|---|---|---|---|\n";
  for (const MethodTrials& m : r.methods) {
    out << "| " << m.name << " |";
    for (int i = 0; i < 6; ++i) out << " " << Cell(PoseColumn(m.pose_errors, i), 2) << " |";
    out << "\n";
  }
  for (const MethodTrials& m : r.methods) {
    if (m.failures > 0) out << "\n" << m.name << ": no estimate in " << m.failures << " trials.\n";
  }
  bool online = false;
  for (const MethodTrials& m : r.methods) online = online || !m.diverged.empty();
  if (online) {
    out << "\n";
    WriteSideBySide(r, out);
  }
  if (r.history.times.empty()) {
    out << "\n";
    return;
  }
  out << "\n### Model error against time (mean over trials, mm)\n\n| t (s) | RMS | RMS p95 |";
  for (const auto& name : r.coordinate_names) out << " " << name << " |";
  out << "\n|---|---|---|";
  for (size_t i = 0; i < r.coordinate_names.size(); ++i) out << "---|";
  out << "\n";
  for (size_t k = 0; k < r.history.times.size(); ++k) {
    out << "| " << Fixed(r.history.times[k], 1) << " | " << Fixed(kMm * r.history.mean_rms[k], 3)
        << " | " << Fixed(kMm * r.history.p95_rms[k], 3) << " |";
    for (int i = 0; i < r.history.mean_errors[k].size(); ++i) {
      out << " " << Fixed(kMm * r.history.mean_errors[k][i], 3) << " |";
    }
    out << "\n";
  }
  for (const MethodTrials& m : r.methods) {
    if (m.converged.empty()) continue;
    out << "\n### Convergence of " << m.name << "\n\n"
        << "- time to reach and stay below " << Fixed(kMm * r.converge_rms, 2)
        << " mm model RMS: " << Cell(m.time_to_converge, 2) << " s\n"
        << "- converged (below " << Fixed(kMm * r.converge_rms, 2) << " mm within "
        << Fixed(r.converge_within, 0) << " s and below " << Fixed(kMm * r.final_rms, 2)
        << " mm at the end): " << Fixed(100.0 * FractionTrue(m.converged), 1) << " % of "
        << m.converged.size() << " trials\n";
  }
  const MethodTrials* dekf = nullptr;
  const MethodTrials* ideal = nullptr;
  for (const MethodTrials& m : r.methods) {
    if (m.name == "dekf") dekf = &m;
    if (m.name == "ideal_model") ideal = &m;
  }
  if (dekf != nullptr && ideal != nullptr) {
    out << "- pose error ratio dekf / ideal_model (mean over trials):";
    for (int i = 0; i < 6; ++i) {
      const double ratio = Summarize(PoseColumn(dekf->pose_errors, i)).mean /
                           Summarize(PoseColumn(ideal->pose_errors, i)).mean;
      out << " " << kPoseKeys[i] << " " << Fixed(ratio, 2);
    }
    out << "\n";
  }
  out << "\nSimulated " << Fixed(r.simulated_seconds, 0) << " s in " << Fixed(r.wall_seconds, 2)
      << " s wall time (" << Fixed(r.simulated_seconds / r.wall_seconds, 0) << "x real time).\n\n";
}

void WriteJsonReport(const ExperimentResults& r, std::ostream& out) {
  out << "{\n  \"scenario\": " << JsonString(r.scenario) << ",\n  \"trials\": " << r.trials
      << ",\n  \"seed\": " << r.seed << ",\n  \"methods\": {";
  for (size_t k = 0; k < r.methods.size(); ++k) {
    const MethodTrials& m = r.methods[k];
    out << (k ? "," : "") << "\n    " << JsonString(m.name) << ": {\n      \"model_error_mm\": {";
    for (size_t i = 0; i < r.coordinate_names.size(); ++i) {
      out << (i ? ", " : "") << JsonString(r.coordinate_names[i]) << ": "
          << Json(Summarize(Column(m.model_errors, static_cast<int>(i), kMm)).mean);
    }
    out << "},\n      \"model_rmse_mm\": " << Json(Summarize(RmsColumn(m.model_errors)).mean)
        << ",\n      \"model_max_error_mm\": " << Json(Summarize(MaxColumn(m.model_errors)).mean)
        << ",\n      \"pose_error\": {";
    for (int i = 0; i < 6; ++i) {
      out << (i ? ", " : "") << "\"" << kPoseKeys[i]
          << "\": " << Json(Summarize(PoseColumn(m.pose_errors, i)).mean);
    }
    out << "},\n      \"model_rmse_mm_stats\": " << JsonStats(RmsColumn(m.model_errors))
        << ",\n      \"model_max_error_mm_stats\": " << JsonStats(MaxColumn(m.model_errors))
        << ",\n      \"failures\": " << m.failures;
    out << ",\n      \"model_rmse_over_trials_mm\": "
        << Json(kMm * RootMeanSquareOverTrials(m.model_errors));
    if (m.crlb_std_consumed.size() > 0) {
      out << ",\n      \"crlb_consumed_views_rms_mm\": "
          << Json(kMm * RootMeanSquare(m.crlb_std_consumed))
          << ",\n      \"consumed_views\": " << m.consumed_frames.size();
    }
    if (const MethodTrials* ba = SameViewsBundleAdjustment(r, m); ba != nullptr && ba != &m) {
      out << ",\n      \"ratio_to_bundle_adjustment\": "
          << Json(RootMeanSquareOverTrials(m.model_errors) /
                  RootMeanSquareOverTrials(ba->model_errors));
    }
    if (!m.diverged.empty()) {
      std::vector<double> finite_nees;
      for (double v : m.nees) {
        if (std::isfinite(v)) finite_nees.push_back(v);
      }
      out << ",\n      \"diverged_fraction\": " << Json(FractionTrue(m.diverged))
          << ",\n      \"nees_mean\": " << Json(Summarize(finite_nees).mean)
          << ",\n      \"us_per_frame\": " << Json(1e6 * Summarize(m.seconds_per_frame).mean)
          << ",\n      \"model_rmse_mm_history\": {\"t_s\": [";
      for (size_t k = 0; k < m.history_times.size(); ++k) {
        out << (k ? ", " : "") << Json(m.history_times[k]);
      }
      out << "], \"rmse\": [";
      for (size_t k = 0; k < m.history_rmse.size(); ++k) {
        out << (k ? ", " : "") << Json(kMm * m.history_rmse[k]);
      }
      out << "]}";
    }
    if (!m.converged.empty()) {
      out << ",\n      \"time_to_1mm_s\": " << Json(Summarize(m.time_to_converge).mean)
          << ",\n      \"time_to_1mm_s_stats\": " << JsonStats(m.time_to_converge)
          << ",\n      \"converged_fraction\": " << Json(FractionTrue(m.converged));
    }
    out << "\n    }";
  }
  out << "\n  }";
  if (r.crlb_std_all_images.size() > 0) {
    const Eigen::VectorXd* bounds[2] = {&r.crlb_std_consumed_views, &r.crlb_std_all_images};
    const char* names[2] = {"consumed_views", "all_images"};
    out << ",\n  \"crlb_std_mm\": {";
    for (int b = 0; b < 2; ++b) {
      out << (b ? ", " : "") << "\"" << names[b] << "\": {";
      for (int i = 0; i < bounds[b]->size(); ++i) {
        out << JsonString(r.coordinate_names[i]) << ": " << Json(kMm * (*bounds[b])[i]) << ", ";
      }
      out << "\"rms\": " << Json(kMm * RootMeanSquare(*bounds[b])) << "}";
    }
    out << "}";
  }
  if (!r.history.times.empty()) {
    out << ",\n  \"model_rmse_mm_history\": {\"t_s\": [";
    for (size_t k = 0; k < r.history.times.size(); ++k) {
      out << (k ? ", " : "") << Json(r.history.times[k]);
    }
    out << "], \"mean\": [";
    for (size_t k = 0; k < r.history.times.size(); ++k) {
      out << (k ? ", " : "") << Json(kMm * r.history.mean_rms[k]);
    }
    out << "]}";
  }
  out << ",\n  \"wall_seconds\": " << Json(r.wall_seconds) << "\n}\n";
}

void WriteHistoryCsv(const ExperimentResults& r, std::ostream& out) {
  out << "t_s,mean_rms_mm,p95_rms_mm";
  for (const auto& name : r.coordinate_names) out << "," << name << "_mm";
  out << "\n";
  for (size_t k = 0; k < r.history.times.size(); ++k) {
    out << r.history.times[k] << "," << kMm * r.history.mean_rms[k] << ","
        << kMm * r.history.p95_rms[k];
    for (int i = 0; i < r.history.mean_errors[k].size(); ++i) {
      out << "," << kMm * r.history.mean_errors[k][i];
    }
    out << "\n";
  }
}

}  // namespace pbvs
