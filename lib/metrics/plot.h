#pragma once
// Small PNG plots for the evaluation (drawn with OpenCV, no plotting stack needed): line
// plots of several series against time, optionally on a log y axis, and histograms.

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

// Writes the plot as a PNG (1000 x 600). Throws std::runtime_error if it cannot write.
void WriteLinePlot(const LinePlot& plot, const std::string& path);

// A histogram of `values` with `bins` bins between their min and max.
void WriteHistogram(const std::vector<double>& values, int bins, const std::string& title,
                    const std::string& x_label, const std::string& path);

}  // namespace pbvs
