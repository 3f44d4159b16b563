#pragma once
// What pbvs_evaluate writes for an evaluated run (RunEvaluation): the series as CSV with their
// plots, the summary as Markdown, and the figures as JSON (what scripts and the closed-loop
// tests read). Lengths in mm and angles in deg here: the report is for people.

#include <cmath>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "evaluation/report_document.h"
#include "evaluation/run_evaluation.h"

namespace pbvs {

// The scalar figures of a run, NaN where the log has none.
struct RunFigures {
  double model_rmse_mm = NAN;       // of the last model
  double model_max_error_mm = NAN;  // largest coordinate error of the last model
  double time_to_1mm_s = NAN;       // model RMS below converge_rms and staying
  double time_to_converged_s = NAN;  // first CONVERGED of the controller
  double servo_final_error_mm = NAN;
  double servo_final_error_deg = NAN;
  double latency_p50_ms = NAN, latency_p99_ms = NAN, latency_max_ms = NAN;
  double exposure_latency_p50_ms = NAN, exposure_latency_p99_ms = NAN;
};
RunFigures SummarizeRun(const RunEvaluation& run);

// The q-quantile (0 < q <= 1) by the nearest-rank rule; NaN for no values.
double NearestRankPercentile(std::vector<double> values, double q);

// Writes model_error, pose_error and servo_error (.csv and .png) and latency.csv with
// latency_histogram.png into out_dir, each only where the run has the series. Returns the
// plots written (a plot is skipped, with a message, when the plotting tool is missing).
// Throws std::runtime_error if a file cannot be written.
std::vector<std::string> WriteRunSeries(const RunEvaluation& run,
                                        const std::filesystem::path& out_dir);

// The report of a run: final model error in the paper's table layout, pose and servo
// errors, convergence, latency, the model EKF's updates and skips, the controller's states
// with their times and reasons, the HOLDs, the channels, then the plots.
ReportDocument RunReport(const RunEvaluation& run, const std::string& log_name,
                         const std::vector<std::string>& plots);

// The summary pbvs_evaluate prints: RunReport as Markdown, the plots as a list of paths.
void WriteRunSummary(const RunEvaluation& run, const std::string& log_name,
                     const std::vector<std::string>& plots, std::ostream& out);

// report.md (RunReport with the plots as images beside it) and report.html (one
// self-contained page: the plots embedded) in out_dir; returns their paths. Throws
// std::runtime_error if one cannot be written.
std::vector<std::string> WriteRunReportFiles(const RunEvaluation& run, const std::string& log_name,
                                             const std::vector<std::string>& plots,
                                             const std::filesystem::path& out_dir);

// The figures as one JSON object (null for a figure the run does not have).
void WriteRunJson(const RunEvaluation& run, std::ostream& out);

}  // namespace pbvs
