// pbvs_evaluate: compares a recorded closed-loop run with SIM_TRUTH. Prints the summary
// (model errors in the paper's table layout, convergence, servo error, latency, channels),
// writes CSV and PNG plots into the output directory, and optionally JSON.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "config/command_line.h"
#include "runtime/process.h"
#include "evaluation/bus_log.h"
#include "metrics/plot.h"
#include "experiment/json_format.h"
#include "evaluation/run_evaluation.h"
#include "experiment/json_format.h"
#include "metrics/error_metrics.h"
#include "lcm_bridge/channels.h"

namespace {

constexpr const char* kUsage = R"(usage: pbvs_evaluate LOG [--out DIR] [--json FILE] [--quiet]

Compares a recorded run (lcm-logger) with SIM_TRUTH. Writes into DIR (default: the log's
directory) model_error.csv/png, pose_error.csv/png, servo_error.csv/png, latency.csv and
latency_histogram.png, and prints the summary. --json FILE writes the figures as JSON.
)";

constexpr double kMm = 1e3, kDeg = 180.0 / M_PI;
const char* const kPoseNames[6] = {"X", "Y", "Z", "phi", "theta", "psi"};

std::string Json(double value) {
  if (!std::isfinite(value)) return "null";
  std::ostringstream out;
  out << std::setprecision(10) << value;
  return out.str();
}

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const size_t rank = static_cast<size_t>(std::ceil(q * values.size()));
  return values[std::max<size_t>(rank, 1) - 1];
}

std::ofstream OpenOrThrow(const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
  return out;
}

int Run(const pbvs::CommandLine& cli) {
  const std::filesystem::path log_path = cli.positional()[0];
  const std::filesystem::path out_dir =
      cli.Get("out", log_path.has_parent_path() ? log_path.parent_path().string() : ".");
  std::filesystem::create_directories(out_dir);
  const pbvs::BusLog log = pbvs::ReadBusLog(log_path.string());
  const pbvs::RunEvaluation r = pbvs::EvaluateRun(log);
  std::vector<std::string> plots;

  // Model error against time.
  if (!r.model_t.empty()) {
    std::ofstream csv = OpenOrThrow(out_dir / "model_error.csv");
    csv << "t_s,rms_mm";
    for (const auto& name : r.coordinate_names) csv << "," << name << "_mm";
    csv << "\n";
    pbvs::LinePlot plot{
        "Model error per coordinate (|estimate - truth|)", "t (s)", "mm", true, {}};
    for (size_t i = 0; i < r.coordinate_names.size(); ++i)
      plot.series.push_back({r.coordinate_names[i], {}, {}});
    plot.series.push_back({"RMS", {}, {}});
    for (size_t k = 0; k < r.model_t.size(); ++k) {
      csv << r.model_t[k] << "," << kMm * r.model_rms[k];
      for (int i = 0; i < r.model_errors[k].size(); ++i) {
        csv << "," << kMm * r.model_errors[k][i];
        plot.series[i].x.push_back(r.model_t[k]);
        plot.series[i].y.push_back(kMm * r.model_errors[k][i]);
      }
      plot.series.back().x.push_back(r.model_t[k]);
      plot.series.back().y.push_back(kMm * r.model_rms[k]);
      csv << "\n";
    }
    pbvs::WriteLinePlot(plot, (out_dir / "model_error.png").string());
    plots.push_back((out_dir / "model_error.png").string());
  }
  // Pose error against time.
  if (!r.pose_t.empty()) {
    std::ofstream csv = OpenOrThrow(out_dir / "pose_error.csv");
    csv << "t_s,x_mm,y_mm,z_mm,phi_deg,theta_deg,psi_deg\n";
    pbvs::LinePlot plot{"Pose error of X_EO (mm for X Y Z, deg for phi theta psi)",
                        "t (s)",
                        "mm | deg",
                        true,
                        {}};
    for (const char* name : kPoseNames) plot.series.push_back({name, {}, {}});
    for (size_t k = 0; k < r.pose_t.size(); ++k) {
      csv << r.pose_t[k];
      for (int i = 0; i < 6; ++i) {
        const double value = (i < 3 ? kMm : kDeg) * r.pose_errors[k][i];
        csv << "," << value;
        plot.series[i].x.push_back(r.pose_t[k]);
        plot.series[i].y.push_back(value);
      }
      csv << "\n";
    }
    pbvs::WriteLinePlot(plot, (out_dir / "pose_error.png").string());
    plots.push_back((out_dir / "pose_error.png").string());
  }
  // Servo error against time.
  if (!r.servo_t.empty()) {
    std::ofstream csv = OpenOrThrow(out_dir / "servo_error.csv");
    csv << "t_s,translation_mm,rotation_deg,mode\n";
    pbvs::LinePlot plot{"True servo error (X_EO against the desired X_EO*)",
                        "t (s)",
                        "mm | deg",
                        true,
                        {{"translation (mm)", {}, {}}, {"rotation (deg)", {}, {}}}};
    for (size_t k = 0; k < r.servo_t.size(); ++k) {
      csv << r.servo_t[k] << "," << kMm * r.servo_translation_error[k] << ","
          << kDeg * r.servo_rotation_error[k] << "," << r.servo_mode[k] << "\n";
      plot.series[0].x.push_back(r.servo_t[k]);
      plot.series[0].y.push_back(kMm * r.servo_translation_error[k]);
      plot.series[1].x.push_back(r.servo_t[k]);
      plot.series[1].y.push_back(kDeg * r.servo_rotation_error[k]);
    }
    pbvs::WriteLinePlot(plot, (out_dir / "servo_error.png").string());
    plots.push_back((out_dir / "servo_error.png").string());
  }
  if (!r.latency_ms.empty()) {
    std::ofstream csv = OpenOrThrow(out_dir / "latency.csv");
    csv << "latency_ms\n";
    for (const double l : r.latency_ms) csv << l << "\n";
    pbvs::WriteHistogram(r.latency_ms, 40, "Latency from image arrival to joint command (servo)",
                         "ms", (out_dir / "latency_histogram.png").string());
    plots.push_back((out_dir / "latency_histogram.png").string());
  }

  // Summary.
  std::ostream& out = std::cout;
  out << std::fixed << std::setprecision(3) << "## Run evaluation: " << log_path.string()
      << "\n\n";
  double model_rmse = std::nan(""), model_max = std::nan("");
  if (!r.model_errors.empty()) {
    const Eigen::VectorXd& e = r.model_errors.back();
    model_rmse = r.model_rms.back();
    model_max = e.maxCoeff();
    out << "### Final model error (mm), " << r.model_t.size() << " model messages\n\n|";
    for (const auto& name : r.coordinate_names) out << " " << name << " |";
    out << " RMS | max |\n|";
    for (size_t i = 0; i < r.coordinate_names.size() + 2; ++i) out << "---|";
    out << "\n|";
    for (int i = 0; i < e.size(); ++i) out << " " << kMm * e[i] << " |";
    out << " " << kMm * model_rmse << " | " << kMm * model_max << " |\n\n";
    out << "time to model RMS < 1 mm (and staying): "
        << (r.time_to_converge >= 0 ? std::to_string(r.time_to_converge) + " s" : "never")
        << "\n";
  } else {
    out << "no TARGET_MODEL with SIM_TRUTH in the log\n";
  }
  if (!r.pose_errors.empty()) {
    out << "final pose error:";
    for (int i = 0; i < 6; ++i) {
      out << " " << kPoseNames[i] << " " << (i < 3 ? kMm : kDeg) * r.pose_errors.back()[i]
          << (i < 3 ? " mm" : " deg");
    }
    out << "\n";
  }
  const double p50 = Percentile(r.latency_ms, 0.5), p99 = Percentile(r.latency_ms, 0.99);
  const double latency_max = Percentile(r.latency_ms, 1.0);
  const double exposure_p50 = Percentile(r.exposure_latency_ms, 0.5);
  const double exposure_p99 = Percentile(r.exposure_latency_ms, 0.99);
  if (!r.servo_t.empty()) {
    out << "servo: controller " << (r.controller_converged ? "CONVERGED" : "not converged")
        << ", true final error " << kMm * r.servo_final_translation_error << " mm, "
        << kDeg * r.servo_final_rotation_error << " deg -> "
        << (r.servo_converged ? "converged" : "NOT converged") << "\n";
  }
  if (r.time_to_controller_converged >= 0.0) {
    out << "controller: CONVERGED at " << r.time_to_controller_converged << " s\n";
  }
  if (!r.final_servo_mode.empty() && r.final_servo_mode != "CONVERGED") {
    out << "controller: ended in " << r.final_servo_mode << " (reason " << r.final_servo_reason
        << "): " << r.final_servo_message << "\n";
  }
  out << "latency image on the bus -> command: p50 " << p50 << " ms, p99 " << p99 << " ms, max "
      << latency_max << " ms (" << r.latency_ms.size() << " servo commands)\n";
  out << "latency image exposure -> command: p50 " << exposure_p50 << " ms, p99 " << exposure_p99
      << " ms (includes the camera's exposure-to-publish time)\n\n";
  if (!r.channels.empty()) {
    const auto images = r.channels.find(pbvs::kCameraImageChannel);
    out << "images: " << (images == r.channels.end() ? 0 : images->second.dropped)
        << " missing from the recording, " << r.images_not_tracked
        << " without a recorded IMAGE_FEATURES frame (never tracked, or the recorder missed "
           "the frame)\n";
  }
  out << "| channel | messages | invalid | rate (Hz) | dropped |\n|---|---|---|---|---|\n";
  for (const auto& [channel, c] : r.channels) {
    out << "| " << channel << " | " << c.count << " | " << c.invalid << " | "
        << std::setprecision(1) << c.rate_hz << " | " << c.dropped << " |\n";
  }
  out << "\nplots:\n";
  for (const std::string& plot : plots) out << "  " << plot << "\n";

  if (cli.Has("json")) {
    std::ofstream json = OpenOrThrow(cli.Get("json", ""));
    json << "{\n  \"model_rmse_mm\": " << Json(kMm * model_rmse)
         << ",\n  \"model_max_error_mm\": " << Json(kMm * model_max)
         << ",\n  \"model_error_mm\": {";
    for (size_t i = 0; i < r.coordinate_names.size(); ++i) {
      json << (i ? ", " : "") << "\"" << r.coordinate_names[i]
           << "\": " << Json(kMm * r.model_errors.back()[static_cast<int>(i)]);
    }
    json << "},\n  \"time_to_1mm_s\": "
         << Json(r.time_to_converge >= 0 ? r.time_to_converge : std::nan(""))
         << ",\n  \"servo_converged\": " << (r.servo_converged ? "true" : "false")
         << ",\n  \"controller_converged\": " << (r.controller_converged ? "true" : "false")
         << ",\n  \"time_to_converged_s\": "
         << Json(r.time_to_controller_converged >= 0 ? r.time_to_controller_converged
                                                      : std::nan(""))
         << ",\n  \"final_mode\": \"" << r.final_servo_mode << "\""
         << ",\n  \"final_reason\": \"" << r.final_servo_reason << "\""
         << ",\n  \"final_message\": " << pbvs::JsonString(r.final_servo_message)
         << ",\n  \"servo_final_error_mm\": "
         << Json(r.servo_t.empty() ? std::nan("") : kMm * r.servo_final_translation_error)
         << ",\n  \"servo_final_error_deg\": "
         << Json(r.servo_t.empty() ? std::nan("") : kDeg * r.servo_final_rotation_error)
         << ",\n  \"latency_p50_ms\": " << Json(p50) << ",\n  \"latency_p99_ms\": " << Json(p99)
         << ",\n  \"latency_max_ms\": " << Json(latency_max)
         << ",\n  \"exposure_latency_p50_ms\": " << Json(exposure_p50)
         << ",\n  \"exposure_latency_p99_ms\": " << Json(exposure_p99)
         << ",\n  \"images_not_tracked\": " << r.images_not_tracked << ",\n  \"rate_hz\": {";
    bool first = true;
    for (const auto& [channel, c] : r.channels) {
      json << (first ? "" : ", ") << "\"" << channel << "\": " << Json(c.rate_hz);
      first = false;
    }
    json << "},\n  \"dropped\": {";
    first = true;
    for (const auto& [channel, c] : r.channels) {
      json << (first ? "" : ", ") << "\"" << channel << "\": " << c.dropped;
      first = false;
    }
    json << "}\n}\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ToolSpec spec{"pbvs_evaluate", kUsage, {"out", "json"}, {"quiet"}, 1, 1, "one log file"};
  return pbvs::RunTool(spec, argc, argv, Run);
}
