#pragma once
// Small PNG plots for the evaluation: line plots of several series against time, optionally
// on a log y axis, and histograms. Drawn by matplotlib: the plot is written as a JSON spec
// (`<path>.plot.json`, removed after) and drawn by tools/pbvs_plot.py, found as PBVS_PLOT if
// that is set, else as `pbvs_plot` beside the running executable (the build puts it in bin/),
// and run by /usr/bin/python3 (else python3 on PATH). Non-finite points are left out.

#include <string>
#include <vector>

namespace pbvs {

struct PlotSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
};

struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_y = false;  // non-positive values are left out on a log axis
  std::vector<PlotSeries> series;
};

// Writes the plot as a PNG (1000 x 600) and returns true. Returns false, without writing, if
// the script, python3 or python3-matplotlib is missing (saying so on stderr once per
// process). Throws std::runtime_error if it cannot write the spec or the script fails.
bool WriteLinePlot(const LinePlot& plot, const std::string& path);

// A histogram of `values` (non-finite ones left out) with `bins` bins between their min and
// max; returns and throws as WriteLinePlot.
bool WriteHistogram(const std::vector<double>& values, int bins, const std::string& title,
                    const std::string& x_label, const std::string& path);

}  // namespace pbvs
