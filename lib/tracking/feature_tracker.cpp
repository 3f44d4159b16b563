#include "tracking/feature_tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace pbvs {

bool IsPredictionFresh(const FeatureFrame& prediction, const GrayImage& image, double max_age_s) {
  const double age_s = static_cast<double>(image.utime - prediction.utime) * 1e-6;
  return std::abs(age_s) <= max_age_s;
}

const ImageFeature* FindFeature(const FeatureFrame& frame, int label) {
  for (const ImageFeature& feature : frame.features) {
    if (feature.label == label) return &feature;
  }
  return nullptr;
}

FeatureFrame MakeFeatureFrame(const GrayImage& image, std::vector<ImageFeature> features,
                              int64_t publish_utime) {
  FeatureFrame frame;
  frame.utime = image.utime;
  frame.publish_utime = publish_utime;
  frame.image_seq = image.seq;
  frame.features = std::move(features);
  return frame;
}

std::vector<int> SortedUniqueLabels(const std::vector<int>& labels) {
  if (labels.empty()) {
    throw std::invalid_argument("tracker labels: expected at least one label, received none");
  }
  std::vector<int> sorted = labels;
  std::sort(sorted.begin(), sorted.end());
  const auto repeated = std::adjacent_find(sorted.begin(), sorted.end());
  if (repeated != sorted.end()) {
    throw std::invalid_argument("tracker labels: expected unique labels, received " +
                                std::to_string(*repeated) + " twice");
  }
  return sorted;
}

}  // namespace pbvs
