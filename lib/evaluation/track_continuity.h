#pragma once
// How continuously the tracker kept its features over a recorded run, and how much room the
// estimator's FEATURE_PREDICTION left it: per-label losses (found -> not found) and
// reacquisitions (not found -> found) in IMAGE_FEATURES, and the distance between each
// prediction and the position then measured in the image it was made for, in pixels and
// as a fraction of the predicted search window.

#include <cstdint>
#include <vector>

#include "metrics/error_metrics.h"
#include "lcm_bridge/bus_types.h"

namespace pbvs {

struct TrackContinuity {
  // Counted from the first IMAGE_FEATURES frame at or after from_utime with every label found
  // (detection start-up is not a loss), in utime order.
  int frames = 0;
  int frames_with_missing = 0;  // frames with at least one label not found
  int missing = 0;              // (frame, label) pairs not found
  int losses = 0;               // per label: found in the previous frame, not in this one
  int reacquisitions = 0;       // per label: not found in the previous frame, found in this
  // FEATURE_PREDICTION against IMAGE_FEATURES of the image it predicts (same image_seq),
  // over the found features it predicted found.
  int frames_predicted = 0;              // counted frames that had a prediction
  SampleStatistics prediction_error_px;  // |uv_measured - uv_predicted|
  // max over axes of |uv_measured - uv_predicted| / window_half_size (> 1: the feature lay
  // outside the window, and only a fallback could find it).
  SampleStatistics window_fraction;
  int outside_window = 0;  // features measured outside their predicted window
  int predicted_lost = 0;  // predicted features not found in that image
};

// `features` and `predictions` as logged (any order). Labels absent from the first counted
// frame are ignored.
TrackContinuity EvaluateTrackContinuity(const std::vector<FeatureFrame>& features,
                                        const std::vector<FeatureFrame>& predictions,
                                        int64_t from_utime = 0);

}  // namespace pbvs
