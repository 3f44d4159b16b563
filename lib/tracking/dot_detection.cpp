#include "tracking/dot_detection.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <numeric>
#include <sstream>

namespace pbvs {

PixelRect ImageRect(const GrayImage& image) { return PixelRect{0, 0, image.width, image.height}; }

PixelRect ClipToImage(const PixelRect& rect, const GrayImage& image) {
  PixelRect clipped;
  clipped.u_begin = std::max(rect.u_begin, 0);
  clipped.v_begin = std::max(rect.v_begin, 0);
  clipped.u_end = std::min(rect.u_end, image.width);
  clipped.v_end = std::min(rect.v_end, image.height);
  return clipped;
}

double DarkBlob::fill_ratio() const {
  return static_cast<double>(area) / (static_cast<double>(bbox_width()) * bbox_height());
}

double DarkBlob::aspect_ratio() const {
  const int long_side = std::max(bbox_width(), bbox_height());
  const int short_side = std::min(bbox_width(), bbox_height());
  return static_cast<double>(long_side) / short_side;
}

int OtsuThreshold(const GrayImage& image, int max_level) {
  std::array<double, 256> histogram{};
  for (const uint8_t value : image.pixels) histogram[value] += 1.0;
  max_level = std::clamp(max_level, 0, 255);
  for (int g = max_level + 1; g < 256; ++g) histogram[g] = 0.0;
  double total = 0.0;
  double sum_all = 0.0;
  for (int g = 0; g < 256; ++g) {
    total += histogram[g];
    sum_all += g * histogram[g];
  }

  double weight_dark = 0.0;
  double sum_dark = 0.0;
  double best_variance = -1.0;
  int best_threshold = 0;
  for (int t = 0; t < max_level; ++t) {
    weight_dark += histogram[t];
    sum_dark += t * histogram[t];
    const double weight_light = total - weight_dark;
    if (weight_dark == 0.0) continue;
    if (weight_light == 0.0) break;
    const double mean_dark = sum_dark / weight_dark;
    const double mean_light = (sum_all - sum_dark) / weight_light;
    const double variance =
        weight_dark * weight_light * (mean_dark - mean_light) * (mean_dark - mean_light);
    if (variance > best_variance) {
      best_variance = variance;
      best_threshold = t;
    }
  }
  return best_threshold;
}

std::vector<DarkBlob> FindDarkBlobs(const GrayImage& image, const PixelRect& roi_in, int threshold,
                                    double min_area, double max_area) {
  std::vector<DarkBlob> blobs;
  const PixelRect roi = ClipToImage(roi_in, image);
  if (roi.empty()) return blobs;
  const int roi_width = roi.u_end - roi.u_begin;
  const int roi_height = roi.v_end - roi.v_begin;
  // 0 = light or not yet seen, 1 = dark and unvisited, 2 = visited.
  std::vector<uint8_t> state(static_cast<size_t>(roi_width) * roi_height, 0);
  for (int v = 0; v < roi_height; ++v) {
    const uint8_t* row = image.pixels.data() + static_cast<size_t>(v + roi.v_begin) * image.width;
    for (int u = 0; u < roi_width; ++u) {
      if (row[u + roi.u_begin] <= threshold) state[static_cast<size_t>(v) * roi_width + u] = 1;
    }
  }

  std::vector<int> stack;
  for (int start = 0; start < roi_width * roi_height; ++start) {
    if (state[start] != 1) continue;
    DarkBlob blob;
    blob.u_min = blob.v_min = INT32_MAX;
    blob.u_max = blob.v_max = INT32_MIN;
    double sum_u = 0.0;
    double sum_v = 0.0;
    state[start] = 2;
    stack.assign(1, start);
    while (!stack.empty()) {
      const int index = stack.back();
      stack.pop_back();
      const int u = index % roi_width;
      const int v = index / roi_width;
      ++blob.area;
      sum_u += u;
      sum_v += v;
      blob.u_min = std::min(blob.u_min, u);
      blob.u_max = std::max(blob.u_max, u);
      blob.v_min = std::min(blob.v_min, v);
      blob.v_max = std::max(blob.v_max, v);
      for (int dv = -1; dv <= 1; ++dv) {
        const int nv = v + dv;
        if (nv < 0 || nv >= roi_height) continue;
        for (int du = -1; du <= 1; ++du) {
          const int nu = u + du;
          if (nu < 0 || nu >= roi_width) continue;
          const int neighbour = nv * roi_width + nu;
          if (state[neighbour] == 1) {
            state[neighbour] = 2;
            stack.push_back(neighbour);
          }
        }
      }
    }
    if (blob.area < min_area || blob.area > max_area) continue;
    blob.touches_border = blob.u_min == 0 || blob.v_min == 0 || blob.u_max == roi_width - 1 ||
                          blob.v_max == roi_height - 1;
    blob.centroid = Vector2(sum_u / blob.area + roi.u_begin, sum_v / blob.area + roi.v_begin);
    blob.u_min += roi.u_begin;
    blob.u_max += roi.u_begin;
    blob.v_min += roi.v_begin;
    blob.v_max += roi.v_begin;
    blobs.push_back(blob);
  }
  return blobs;
}

AreaRankLabelling LabelByAreaRank(const std::vector<double>& areas, const std::vector<int>& labels,
                                  const std::vector<double>& diameters, double min_area_ratio) {
  AreaRankLabelling result;
  if (areas.size() != labels.size()) {
    result.refusal = "expected " + std::to_string(labels.size()) + " dots, received " +
                     std::to_string(areas.size());
    return result;
  }
  std::vector<size_t> by_area(areas.size());
  std::iota(by_area.begin(), by_area.end(), 0);
  std::sort(by_area.begin(), by_area.end(),
            [&](size_t a, size_t b) { return areas[a] < areas[b]; });
  std::vector<size_t> by_diameter(labels.size());
  std::iota(by_diameter.begin(), by_diameter.end(), 0);
  std::sort(by_diameter.begin(), by_diameter.end(),
            [&](size_t a, size_t b) { return diameters[a] < diameters[b]; });

  result.min_area_ratio = areas.size() < 2 ? 0.0 : std::numeric_limits<double>::infinity();
  for (size_t k = 1; k < by_area.size(); ++k) {
    const double smaller = areas[by_area[k - 1]];
    const double ratio = smaller > 0.0 ? areas[by_area[k]] / smaller : 0.0;
    result.min_area_ratio = std::min(result.min_area_ratio, ratio);
  }
  if (by_area.size() >= 2 && result.min_area_ratio < min_area_ratio) {
    std::ostringstream refusal;
    refusal << "expected consecutive dot area ratios >= " << min_area_ratio
            << ", received a ratio of " << result.min_area_ratio;
    result.refusal = refusal.str();
    return result;
  }
  result.labels.assign(areas.size(), 0);
  for (size_t k = 0; k < by_area.size(); ++k) {
    result.labels[by_area[k]] = labels[by_diameter[k]];
  }
  result.ok = true;
  return result;
}

}  // namespace pbvs
