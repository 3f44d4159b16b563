#include "evaluation/track_continuity.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

namespace pbvs {
namespace {

const ImageFeature* Find(const FeatureFrame& frame, int label) {
  for (const ImageFeature& feature : frame.features) {
    if (feature.label == label) return &feature;
  }
  return nullptr;
}

bool AllFound(const FeatureFrame& frame) {
  return !frame.features.empty() && std::all_of(frame.features.begin(), frame.features.end(),
                                                [](const ImageFeature& f) { return f.found; });
}

}  // namespace

TrackContinuity EvaluateTrackContinuity(const std::vector<FeatureFrame>& features,
                                        const std::vector<FeatureFrame>& predictions,
                                        int64_t from_utime) {
  std::vector<const FeatureFrame*> frames;
  for (const FeatureFrame& frame : features) frames.push_back(&frame);
  std::stable_sort(frames.begin(), frames.end(), [](const FeatureFrame* a, const FeatureFrame* b) {
    return a->utime < b->utime;
  });
  const auto start = std::find_if(frames.begin(), frames.end(), [&](const FeatureFrame* f) {
    return f->utime >= from_utime && AllFound(*f);
  });
  TrackContinuity result;
  if (start == frames.end()) return result;

  // The latest prediction made for each image.
  std::unordered_map<int64_t, const FeatureFrame*> prediction_for_seq;
  for (const FeatureFrame& prediction : predictions) {
    const FeatureFrame*& slot = prediction_for_seq[prediction.image_seq];
    if (slot == nullptr || prediction.publish_utime >= slot->publish_utime) slot = &prediction;
  }

  std::map<int, bool> found_before;
  for (const ImageFeature& feature : (*start)->features) found_before[feature.label] = true;
  std::vector<double> errors, fractions;
  for (auto it = start; it != frames.end(); ++it) {
    const FeatureFrame& frame = **it;
    ++result.frames;
    bool any_missing = false;
    for (auto& [label, was_found] : found_before) {
      const ImageFeature* feature = Find(frame, label);
      const bool found = feature != nullptr && feature->found;
      if (!found) {
        any_missing = true;
        ++result.missing;
      }
      if (was_found && !found) ++result.losses;
      if (!was_found && found) ++result.reacquisitions;
      was_found = found;
    }
    if (any_missing) ++result.frames_with_missing;

    const auto predicted = prediction_for_seq.find(frame.image_seq);
    if (predicted == prediction_for_seq.end()) continue;
    ++result.frames_predicted;
    for (const ImageFeature& guess : predicted->second->features) {
      if (!guess.found || found_before.count(guess.label) == 0) continue;
      const ImageFeature* measured = Find(frame, guess.label);
      if (measured == nullptr || !measured->found) {
        ++result.predicted_lost;
        continue;
      }
      const Vector2 error = measured->uv - guess.uv;
      errors.push_back(error.norm());
      const Vector2 window = guess.window_half_size;
      if (window.x() > 0.0 && window.y() > 0.0) {
        const double fraction =
            std::max(std::abs(error.x()) / window.x(), std::abs(error.y()) / window.y());
        fractions.push_back(fraction);
        if (fraction > 1.0) ++result.outside_window;
      }
    }
  }
  result.prediction_error_px = Summarize(errors);
  result.window_fraction = Summarize(fractions);
  return result;
}

}  // namespace pbvs
