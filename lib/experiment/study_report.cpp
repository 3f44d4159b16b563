#include "experiment/study_report.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "metrics/plot.h"
#include "metrics/error_metrics.h"

namespace pbvs {
namespace {

constexpr double kMm = 1e3;

std::string Fixed(double value, int digits) {
  if (!std::isfinite(value)) return "n/a";
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

const MethodTrials* Find(const ExperimentResults& r, const std::string& name) {
  for (const MethodTrials& m : r.methods) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

double DivergedPercent(const MethodTrials& m) {
  if (m.diverged.empty()) return std::nan("");
  int count = 0;
  for (const bool d : m.diverged) count += d ? 1 : 0;
  return 100.0 * count / static_cast<double>(m.diverged.size());
}

}  // namespace

void WriteModelRmsePlot(const ExperimentResults& r, const std::string& path) {
  LinePlot plot;
  plot.title = r.scenario + ": model RMSE over " + std::to_string(r.trials) + " trials";
  plot.x_label = "t (s)";
  plot.y_label = "model RMSE (mm)";
  plot.log_y = true;
  double end_time = 0.0;
  for (const MethodTrials& m : r.methods) {
    if (!m.has_model || m.history_times.empty()) continue;
    PlotSeries series{m.name, m.history_times, {}};
    for (double rmse : m.history_rmse) series.y.push_back(kMm * rmse);
    end_time = std::max(end_time, m.history_times.back());
    plot.series.push_back(std::move(series));
  }
  if (r.crlb_std_all_images.size() > 0 && end_time > 0.0) {
    const double bound = kMm * RootMeanSquare(r.crlb_std_all_images);
    plot.series.push_back({"CRLB, all images", {0.0, end_time}, {bound, bound}});
  }
  WriteLinePlot(plot, path);
}

void WriteStudySummary(const Study& study, const std::vector<ExperimentResults>& results,
                       std::ostream& out) {
  std::vector<std::string> names;  // online estimators and batch rows, first variant's order
  for (const ExperimentResults& r : results) {
    for (const MethodTrials& m : r.methods) {
      if (!m.has_model || (m.diverged.empty() && !m.offline)) continue;
      bool known = false;
      for (const std::string& name : names) known = known || name == m.name;
      if (!known) names.push_back(m.name);
    }
  }
  out << "| Variant | trials |";
  for (const std::string& name : names) out << " " << name << " RMSE (mm) [div %] |";
  out << " primary / CRLB own views | primary / CRLB all images | primary converged % |\n|---|---|";
  for (size_t i = 0; i < names.size() + 3; ++i) out << "---|";
  out << "\n";
  for (size_t v = 0; v < results.size(); ++v) {
    const ExperimentResults& r = results[v];
    out << "| " << study.variants[v].name << " | " << r.trials << " |";
    for (const std::string& name : names) {
      const MethodTrials* m = Find(r, name);
      if (m == nullptr) {
        out << " - |";
        continue;
      }
      out << " " << Fixed(kMm * RootMeanSquareOverTrials(m->model_errors), 3);
      if (!m->diverged.empty()) out << " [" << Fixed(DivergedPercent(*m), 0) << "]";
      out << " |";
    }
    const MethodTrials* primary = Find(r, r.primary);
    double own = std::nan(""), all = std::nan(""), converged = std::nan("");
    if (primary != nullptr) {
      const double rmse = RootMeanSquareOverTrials(primary->model_errors);
      if (primary->crlb_std_consumed.size() > 0) {
        own = rmse / RootMeanSquare(primary->crlb_std_consumed);
      }
      if (r.crlb_std_all_images.size() > 0) all = rmse / RootMeanSquare(r.crlb_std_all_images);
      int count = 0;
      for (const bool c : primary->converged) count += c ? 1 : 0;
      if (!primary->converged.empty()) converged = 100.0 * count / primary->converged.size();
    }
    out << " " << Fixed(own, 2) << " | " << Fixed(all, 2) << " | " << Fixed(converged, 0) << " |\n";
  }
}

}  // namespace pbvs
