#include "evaluation/run_report.h"

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "lcm_bridge/channels.h"
#include "metrics/json_format.h"
#include "metrics/plot.h"

namespace pbvs {
namespace {

constexpr double kMm = 1e3, kDeg = 180.0 / M_PI;
const char* const kPoseNames[6] = {"X", "Y", "Z", "phi", "theta", "psi"};

std::ofstream OpenOrThrow(const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
  return out;
}

// One CSV of series against t and its line plot, on a log y axis (errors span decades).
struct PlottedColumn {
  std::string name;  // in the legend
  size_t column;     // index into the row's values
};
class SeriesTable {
 public:
  SeriesTable(const std::string& title, const std::string& y_label,
              std::vector<std::string> columns, const std::vector<PlottedColumn>& plotted)
      : columns_(std::move(columns)), plotted_(plotted) {
    plot_.title = title;
    plot_.x_label = "t (s)";
    plot_.y_label = y_label;
    plot_.log_y = true;
    for (const PlottedColumn& p : plotted_) plot_.series.push_back({p.name, {}, {}});
  }
  // One row: t, the values (one per column but the last, `tail`, which is text).
  void Add(double t, const std::vector<double>& values, const std::string& tail = "") {
    rows_ << t;
    for (const double v : values) rows_ << "," << v;
    if (!tail.empty()) rows_ << "," << tail;
    rows_ << "\n";
    for (size_t i = 0; i < plotted_.size(); ++i) {
      plot_.series[i].x.push_back(t);
      plot_.series[i].y.push_back(values.at(plotted_[i].column));
    }
  }
  // Writes <stem>.csv and <stem>.png; adds the plot to `plots` if it was drawn.
  void Write(const std::filesystem::path& out_dir, const std::string& stem,
             std::vector<std::string>* plots) const {
    std::ofstream csv = OpenOrThrow(out_dir / (stem + ".csv"));
    csv << "t_s";
    for (const std::string& column : columns_) csv << "," << column;
    csv << "\n" << rows_.str();
    const std::string png = (out_dir / (stem + ".png")).string();
    if (WriteLinePlot(plot_, png)) plots->push_back(png);
  }

 private:
  std::vector<std::string> columns_;
  std::vector<PlottedColumn> plotted_;
  std::ostringstream rows_;
  LinePlot plot_;
};

}  // namespace

double NearestRankPercentile(std::vector<double> values, double q) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  const size_t rank = static_cast<size_t>(std::ceil(q * values.size()));
  return values[std::max<size_t>(rank, 1) - 1];
}

RunFigures SummarizeRun(const RunEvaluation& r) {
  RunFigures f;
  if (!r.model_errors.empty()) {
    f.model_rmse_mm = kMm * r.model_rms.back();
    f.model_max_error_mm = kMm * r.model_errors.back().maxCoeff();
  }
  if (r.time_to_converge >= 0.0) f.time_to_1mm_s = r.time_to_converge;
  if (r.time_to_controller_converged >= 0.0) f.time_to_converged_s = r.time_to_controller_converged;
  if (!r.servo_t.empty()) {
    f.servo_final_error_mm = kMm * r.servo_final_translation_error;
    f.servo_final_error_deg = kDeg * r.servo_final_rotation_error;
  }
  f.latency_p50_ms = NearestRankPercentile(r.latency_ms, 0.5);
  f.latency_p99_ms = NearestRankPercentile(r.latency_ms, 0.99);
  f.latency_max_ms = NearestRankPercentile(r.latency_ms, 1.0);
  f.exposure_latency_p50_ms = NearestRankPercentile(r.exposure_latency_ms, 0.5);
  f.exposure_latency_p99_ms = NearestRankPercentile(r.exposure_latency_ms, 0.99);
  return f;
}

std::vector<std::string> WriteRunSeries(const RunEvaluation& r,
                                        const std::filesystem::path& out_dir) {
  std::vector<std::string> plots;
  if (!r.model_t.empty()) {
    // Written: the RMS, then each coordinate; plotted: each coordinate, then the RMS.
    std::vector<std::string> columns{"rms_mm"};
    std::vector<PlottedColumn> plotted;
    for (size_t i = 0; i < r.coordinate_names.size(); ++i) {
      columns.push_back(r.coordinate_names[i] + "_mm");
      plotted.push_back({r.coordinate_names[i], i + 1});
    }
    plotted.push_back({"RMS", 0});
    SeriesTable table("Model error per coordinate (|estimate - truth|)", "mm", columns, plotted);
    for (size_t k = 0; k < r.model_t.size(); ++k) {
      std::vector<double> row{kMm * r.model_rms[k]};
      for (int i = 0; i < r.model_errors[k].size(); ++i) row.push_back(kMm * r.model_errors[k][i]);
      table.Add(r.model_t[k], row);
    }
    table.Write(out_dir, "model_error", &plots);
  }
  if (!r.pose_t.empty()) {
    std::vector<PlottedColumn> plotted;
    for (size_t i = 0; i < 6; ++i) plotted.push_back({kPoseNames[i], i});
    SeriesTable table("Pose error of X_EO (mm for X Y Z, deg for phi theta psi)", "mm | deg",
                      {"x_mm", "y_mm", "z_mm", "phi_deg", "theta_deg", "psi_deg"}, plotted);
    for (size_t k = 0; k < r.pose_t.size(); ++k) {
      std::vector<double> row;
      for (int i = 0; i < 6; ++i) row.push_back((i < 3 ? kMm : kDeg) * r.pose_errors[k][i]);
      table.Add(r.pose_t[k], row);
    }
    table.Write(out_dir, "pose_error", &plots);
  }
  if (!r.servo_t.empty()) {
    SeriesTable table("True servo error (X_EO against the desired X_EO*)", "mm | deg",
                      {"translation_mm", "rotation_deg", "mode"},
                      {{"translation (mm)", 0}, {"rotation (deg)", 1}});
    for (size_t k = 0; k < r.servo_t.size(); ++k) {
      table.Add(r.servo_t[k],
                {kMm * r.servo_translation_error[k], kDeg * r.servo_rotation_error[k]},
                std::to_string(r.servo_mode[k]));
    }
    table.Write(out_dir, "servo_error", &plots);
  }
  if (!r.latency_ms.empty()) {
    std::ofstream csv = OpenOrThrow(out_dir / "latency.csv");
    csv << "latency_ms\n";
    for (const double l : r.latency_ms) csv << l << "\n";
    const std::string png = (out_dir / "latency_histogram.png").string();
    if (WriteHistogram(r.latency_ms, 40, "Latency from image arrival to joint command (servo)",
                       "ms", png)) {
      plots.push_back(png);
    }
  }
  return plots;
}

namespace {

std::string Fixed(double value, int decimals = 3) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(decimals) << value;
  return text.str();
}

// The controller's states, the HOLDs and the model EKF's activity (evaluation/state_timeline.h).
void AddTimeline(const StateTimeline& timeline, ReportDocument* doc) {
  if (timeline.spans.empty()) return;
  doc->Heading(3, "Controller states (" + std::to_string(timeline.spans.size()) + " spans)");
  std::vector<std::vector<std::string>> rows;
  for (const StateSpan& span : timeline.spans) {
    rows.push_back({span.mode, Fixed(span.start_s), Fixed(span.end_s), Fixed(span.duration_s()),
                    span.reason, span.message});
  }
  doc->Table({"state", "from (s)", "to (s)", "duration (s)", "reason", "message"},
             std::move(rows));
  doc->Text("time from start to CONVERGED: " +
            (timeline.time_to_converged_s >= 0.0 ? Fixed(timeline.time_to_converged_s) + " s"
                                                 : std::string("never")));
  doc->Text("HOLDs: " + std::to_string(timeline.holds.size()) + ", " +
            Fixed(timeline.hold_total_s) + " s in all");
  if (!timeline.holds.empty()) {
    std::vector<std::vector<std::string>> holds;
    for (const StateSpan& hold : timeline.holds) {
      holds.push_back({Fixed(hold.start_s), Fixed(hold.duration_s()), hold.reason, hold.message});
    }
    doc->Table({"HOLD from (s)", "duration (s)", "reason", "message"}, std::move(holds));
  }
}

void AddModelActivity(const ModelActivity& m, ReportDocument* doc) {
  doc->Text("model EKF: " + std::to_string(m.updates) + " updates, " +
            std::to_string(m.versions) + " model versions, " + std::to_string(m.skips()) +
            " skips (" + std::to_string(m.skips_feature_missing) + " feature missing, " +
            std::to_string(m.skips_low_parallax) + " low parallax, " +
            std::to_string(m.skips_degenerate) + " degenerate)" +
            (m.last_skip_reason.empty() ? "" : "; last skip: " + m.last_skip_reason));
}

}  // namespace

ReportDocument RunReport(const RunEvaluation& r, const std::string& log_name,
                         const std::vector<std::string>& plots) {
  const RunFigures f = SummarizeRun(r);
  ReportDocument doc;
  doc.Heading(2, "Run evaluation: " + log_name);
  if (!r.model_errors.empty()) {
    const Eigen::VectorXd& e = r.model_errors.back();
    doc.Heading(3, "Final model error (mm), " + std::to_string(r.model_t.size()) +
                       " model messages");
    std::vector<std::string> header = r.coordinate_names;
    header.push_back("RMS");
    header.push_back("max");
    std::vector<std::string> row;
    for (int i = 0; i < e.size(); ++i) row.push_back(Fixed(kMm * e[i]));
    row.push_back(Fixed(f.model_rmse_mm));
    row.push_back(Fixed(f.model_max_error_mm));
    doc.Table(header, {row});
    doc.Text("time to model RMS < 1 mm (and staying): " +
             (r.time_to_converge >= 0 ? std::to_string(r.time_to_converge) + " s"
                                      : std::string("never")));
  } else {
    doc.Text("no TARGET_MODEL with SIM_TRUTH in the log");
  }
  if (!r.pose_errors.empty()) {
    std::string line = "final pose error:";
    for (int i = 0; i < 6; ++i) {
      line += std::string(" ") + kPoseNames[i] + " " +
              Fixed((i < 3 ? kMm : kDeg) * r.pose_errors.back()[i]) + (i < 3 ? " mm" : " deg");
    }
    doc.Text(line);
  }
  if (!r.servo_t.empty()) {
    doc.Text(std::string("servo: controller ") +
             (r.controller_converged ? "CONVERGED" : "not converged") + ", true final error " +
             Fixed(f.servo_final_error_mm) + " mm, " + Fixed(f.servo_final_error_deg) +
             " deg -> " + (r.servo_converged ? "converged" : "NOT converged"));
  }
  if (r.time_to_controller_converged >= 0.0) {
    doc.Text("controller: CONVERGED at " + Fixed(r.time_to_controller_converged) + " s");
  }
  if (!r.final_servo_mode.empty() && r.final_servo_mode != "CONVERGED") {
    doc.Text("controller: ended in " + r.final_servo_mode + " (reason " + r.final_servo_reason +
             "): " + r.final_servo_message);
  }
  doc.Text("latency image on the bus -> command: p50 " + Fixed(f.latency_p50_ms) + " ms, p99 " +
           Fixed(f.latency_p99_ms) + " ms, max " + Fixed(f.latency_max_ms) + " ms (" +
           std::to_string(r.latency_ms.size()) + " servo commands)");
  doc.Text("latency image exposure -> command: p50 " + Fixed(f.exposure_latency_p50_ms) +
           " ms, p99 " + Fixed(f.exposure_latency_p99_ms) +
           " ms (includes the camera's exposure-to-publish time)");
  if (!r.target_models_seen) {
    doc.Text("model EKF: no TARGET_MODEL in the log");
  } else {
    AddModelActivity(r.timeline.model, &doc);
  }
  AddTimeline(r.timeline, &doc);
  doc.Heading(3, "Channels");
  if (!r.channels.empty()) {
    const auto images = r.channels.find(kCameraImageChannel);
    doc.Text("images: " + std::to_string(images == r.channels.end() ? 0 : images->second.dropped) +
             " missing from the recording, " + std::to_string(r.images_not_tracked) +
             " without a recorded IMAGE_FEATURES frame (never tracked, or the recorder missed "
             "the frame)");
  }
  std::vector<std::vector<std::string>> channels;
  for (const auto& [channel, c] : r.channels) {
    channels.push_back({channel, std::to_string(c.count), std::to_string(c.invalid),
                        Fixed(c.rate_hz, 1), std::to_string(c.dropped)});
  }
  doc.Table({"channel", "messages", "invalid", "rate (Hz)", "dropped"}, std::move(channels));
  doc.Plots(plots);
  return doc;
}

void WriteRunSummary(const RunEvaluation& r, const std::string& log_name,
                     const std::vector<std::string>& plots, std::ostream& out) {
  RenderMarkdown(RunReport(r, log_name, plots), /*images=*/false, "", out);
}

std::vector<std::string> WriteRunReportFiles(const RunEvaluation& r, const std::string& log_name,
                                             const std::vector<std::string>& plots,
                                             const std::filesystem::path& out_dir) {
  const ReportDocument doc = RunReport(r, log_name, plots);
  const std::filesystem::path md = out_dir / "report.md";
  const std::filesystem::path html = out_dir / "report.html";
  {
    std::ofstream out = OpenOrThrow(md);
    RenderMarkdown(doc, /*images=*/true, out_dir.string(), out);
  }
  {
    std::ofstream out = OpenOrThrow(html);
    RenderHtml(doc, "pbvs-dekf run: " + log_name, out);
  }
  return {md.string(), html.string()};
}

void WriteRunJson(const RunEvaluation& r, std::ostream& json) {
  const RunFigures f = SummarizeRun(r);
  json << "{\n  \"model_rmse_mm\": " << Json(f.model_rmse_mm)
       << ",\n  \"model_max_error_mm\": " << Json(f.model_max_error_mm)
       << ",\n  \"model_error_mm\": {";
  for (size_t i = 0; i < r.coordinate_names.size() && !r.model_errors.empty(); ++i) {
    json << (i ? ", " : "") << "\"" << r.coordinate_names[i]
         << "\": " << Json(kMm * r.model_errors.back()[static_cast<int>(i)]);
  }
  json << "},\n  \"time_to_1mm_s\": " << Json(f.time_to_1mm_s)
       << ",\n  \"servo_converged\": " << (r.servo_converged ? "true" : "false")
       << ",\n  \"controller_converged\": " << (r.controller_converged ? "true" : "false")
       << ",\n  \"time_to_converged_s\": " << Json(f.time_to_converged_s)
       << ",\n  \"final_mode\": " << JsonString(r.final_servo_mode)
       << ",\n  \"final_reason\": " << JsonString(r.final_servo_reason)
       << ",\n  \"final_message\": " << JsonString(r.final_servo_message)
       << ",\n  \"servo_final_error_mm\": " << Json(f.servo_final_error_mm)
       << ",\n  \"servo_final_error_deg\": " << Json(f.servo_final_error_deg)
       << ",\n  \"latency_p50_ms\": " << Json(f.latency_p50_ms)
       << ",\n  \"latency_p99_ms\": " << Json(f.latency_p99_ms)
       << ",\n  \"latency_max_ms\": " << Json(f.latency_max_ms)
       << ",\n  \"exposure_latency_p50_ms\": " << Json(f.exposure_latency_p50_ms)
       << ",\n  \"exposure_latency_p99_ms\": " << Json(f.exposure_latency_p99_ms)
       << ",\n  \"images_not_tracked\": " << r.images_not_tracked
       << ",\n  \"model_updates\": " << r.timeline.model.updates
       << ",\n  \"model_skips\": {\"feature_missing\": " << r.timeline.model.skips_feature_missing
       << ", \"low_parallax\": " << r.timeline.model.skips_low_parallax
       << ", \"degenerate\": " << r.timeline.model.skips_degenerate
       << ", \"last_reason\": " << JsonString(r.timeline.model.last_skip_reason) << "}"
       << ",\n  \"holds\": " << r.timeline.holds.size()
       << ",\n  \"hold_total_s\": " << Json(r.timeline.hold_total_s) << ",\n  \"states\": [";
  for (size_t i = 0; i < r.timeline.spans.size(); ++i) {
    const StateSpan& span = r.timeline.spans[i];
    json << (i ? ", " : "") << "{\"mode\": " << JsonString(span.mode)
         << ", \"start_s\": " << Json(span.start_s) << ", \"duration_s\": "
         << Json(span.duration_s()) << ", \"reason\": " << JsonString(span.reason)
         << ", \"message\": " << JsonString(span.message) << "}";
  }
  json << "],\n  \"rate_hz\": {";
  bool first = true;
  for (const auto& [channel, c] : r.channels) {
    json << (first ? "" : ", ") << JsonString(channel) << ": " << Json(c.rate_hz);
    first = false;
  }
  json << "},\n  \"dropped\": {";
  first = true;
  for (const auto& [channel, c] : r.channels) {
    json << (first ? "" : ", ") << JsonString(channel) << ": " << c.dropped;
    first = false;
  }
  json << "}\n}\n";
}

}  // namespace pbvs
