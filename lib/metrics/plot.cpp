#include "metrics/plot.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace pbvs {
namespace {

constexpr int kWidth = 1000, kHeight = 600;
constexpr int kLeft = 90, kRight = 230, kTop = 60, kBottom = 70;
const cv::Scalar kBlack(0, 0, 0), kGrid(225, 225, 225);
// Tableau-like colours (BGR).
const cv::Scalar kColours[] = {{180, 119, 31},  {14, 127, 255}, {44, 160, 44},   {40, 39, 214},
                               {189, 103, 148}, {75, 86, 140},  {194, 119, 227}, {127, 127, 127},
                               {34, 189, 188},  {207, 190, 23}};

std::string Label(double value) {
  std::ostringstream out;
  out << std::setprecision(3) << value;
  return out.str();
}

void Text(cv::Mat* image, const std::string& text, cv::Point at, double scale = 0.5) {
  cv::putText(*image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, kBlack, 1, cv::LINE_AA);
}

struct Axes {
  double x0, x1, y0, y1;
  bool log_y;
  cv::Point2d Map(double x, double y) const {
    const double u = kLeft + (x - x0) / (x1 - x0) * (kWidth - kLeft - kRight);
    const double yy = log_y ? std::log10(y) : y;
    const double v = kHeight - kBottom - (yy - y0) / (y1 - y0) * (kHeight - kTop - kBottom);
    return {u, v};
  }
};

void Frame(cv::Mat* image, const Axes& axes, const std::string& title, const std::string& x_label,
           const std::string& y_label) {
  for (int i = 0; i <= 5; ++i) {
    const double x = axes.x0 + i * (axes.x1 - axes.x0) / 5.0;
    const double yy = axes.y0 + i * (axes.y1 - axes.y0) / 5.0;
    const double y = axes.log_y ? std::pow(10.0, yy) : yy;
    const cv::Point2d px = axes.Map(x, axes.log_y ? std::pow(10.0, axes.y0) : axes.y0);
    const cv::Point2d py = axes.Map(axes.x0, y);
    cv::line(*image, {static_cast<int>(px.x), kTop}, {static_cast<int>(px.x), kHeight - kBottom},
             kGrid, 1);
    cv::line(*image, {kLeft, static_cast<int>(py.y)}, {kWidth - kRight, static_cast<int>(py.y)},
             kGrid, 1);
    Text(image, Label(x), {static_cast<int>(px.x) - 15, kHeight - kBottom + 20});
    Text(image, Label(y), {8, static_cast<int>(py.y) + 5});
  }
  cv::rectangle(*image, {kLeft, kTop}, {kWidth - kRight, kHeight - kBottom}, kBlack, 1);
  Text(image, title, {kLeft, kTop - 36}, 0.65);  // the title above the y label
  Text(image, x_label, {(kWidth - kRight + kLeft) / 2 - 40, kHeight - 20});
  Text(image, y_label + (axes.log_y ? " (log)" : ""), {8, kTop - 10});
}

void Save(const cv::Mat& image, const std::string& path) {
  if (!cv::imwrite(path, image)) throw std::runtime_error("cannot write plot '" + path + "'");
}

}  // namespace

void WriteLinePlot(const LinePlot& plot, const std::string& path) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const PlotSeries& s : plot.series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (plot.log_y && s.y[i] <= 0.0)) {
        continue;
      }
      const double y = plot.log_y ? std::log10(s.y[i]) : s.y[i];
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  if (!std::isfinite(x0)) x0 = 0.0, x1 = 1.0, y0 = 0.0, y1 = 1.0;
  if (x1 <= x0) x1 = x0 + 1.0;
  if (y1 <= y0) y1 = y0 + (plot.log_y ? 1.0 : std::max(1e-9, std::abs(y0)));
  if (!plot.log_y && y0 > 0.0) y0 = 0.0;
  const double pad = 0.05 * (y1 - y0);
  const Axes axes{x0, x1, plot.log_y ? y0 - pad : y0, y1 + pad, plot.log_y};
  cv::Mat image(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  Frame(&image, axes, plot.title, plot.x_label, plot.y_label);
  for (size_t k = 0; k < plot.series.size(); ++k) {
    const PlotSeries& s = plot.series[k];
    const cv::Scalar colour = kColours[k % (sizeof(kColours) / sizeof(kColours[0]))];
    std::vector<cv::Point> points;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (plot.log_y && s.y[i] <= 0.0)) {
        continue;
      }
      const cv::Point2d p = axes.Map(s.x[i], s.y[i]);
      points.emplace_back(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
    }
    if (points.size() == 1) cv::circle(image, points[0], 3, colour, cv::FILLED, cv::LINE_AA);
    if (points.size() > 1) cv::polylines(image, points, false, colour, 2, cv::LINE_AA);
    const int legend_y = kTop + 10 + 22 * static_cast<int>(k);
    cv::line(image, {kWidth - kRight + 15, legend_y}, {kWidth - kRight + 40, legend_y}, colour, 3);
    Text(&image, s.name, {kWidth - kRight + 48, legend_y + 5});
  }
  Save(image, path);
}

void WriteHistogram(const std::vector<double>& values, int bins, const std::string& title,
                    const std::string& x_label, const std::string& path) {
  std::vector<double> finite;
  for (const double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  bins = std::max(1, bins);
  double lo = finite.empty() ? 0.0 : *std::min_element(finite.begin(), finite.end());
  double hi = finite.empty() ? 1.0 : *std::max_element(finite.begin(), finite.end());
  if (hi <= lo) hi = lo + 1.0;
  std::vector<int> counts(bins, 0);
  for (const double v : finite) {
    ++counts[std::min(bins - 1, static_cast<int>((v - lo) / (hi - lo) * bins))];
  }
  const int max_count = std::max(1, *std::max_element(counts.begin(), counts.end()));
  const Axes axes{lo, hi, 0.0, 1.05 * max_count, false};
  cv::Mat image(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  Frame(&image, axes, title, x_label, "count");
  for (int b = 0; b < bins; ++b) {
    const cv::Point2d a = axes.Map(lo + b * (hi - lo) / bins, 0.0);
    const cv::Point2d c = axes.Map(lo + (b + 1) * (hi - lo) / bins, counts[b]);
    cv::rectangle(image, cv::Point(static_cast<int>(a.x) + 1, static_cast<int>(c.y)),
                  cv::Point(static_cast<int>(c.x) - 1, static_cast<int>(a.y)), kColours[0],
                  cv::FILLED);
  }
  Save(image, path);
}

}  // namespace pbvs
