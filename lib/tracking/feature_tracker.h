#pragma once
// The tracker's front-end interface: one grey image (and, when the estimator sent a fresh
// one, its FEATURE_PREDICTION) in, one labelled feature per configured label out. The
// `dots` (dot_tracker.h) and `apriltag` (apriltag_tracker.h) front-ends implement it; the
// process (app/tracker_main.cpp) only sees this header.
//
// Pixel convention: every uv here and on the bus follows image_feature_t and lib/camera: the
// centre of pixel (column i, row j) is (i, j), as in ViSP and OpenCV. A front-end whose
// detector reports another convention converts at its boundary and nowhere else.

#include <cstdint>
#include <string>
#include <vector>

#include "lcm_bridge/bus_types.h"

namespace pbvs {

// Bus uv = ViSP/OpenCV uv + kPixelCentreOffset (pixels, both axes): the same convention.
inline constexpr double kPixelCentreOffset = 0.0;

// Cumulative event counts of a front-end since construction (or Reset()).
struct TrackerCounters {
  int64_t frames = 0;              // images processed
  int64_t features_found = 0;      // sum over frames of the labels reported found
  int64_t lost = 0;                // a label found in one frame and not in the next
  int64_t relabelled = 0;          // a label found again after it was lost
  int64_t detections = 0;          // full-image detection runs
  int64_t detection_refusals = 0;  // detections that labelled nothing (count, ambiguity)
  int64_t label_conflicts = 0;     // detection and tracking disagreed; the labels were dropped
};

class FeatureTracker {
 public:
  virtual ~FeatureTracker() = default;

  // One feature per configured label, in ascending label order, with the label, uv and found
  // set (window_half_size and std_px stay 0: these are measurements). `prediction` is the
  // estimator's FEATURE_PREDICTION for this image, or nullptr if none is fresh (see
  // IsPredictionFresh); only its features with found = true are used. A label that cannot be
  // told with certainty is reported not found rather than guessed.
  virtual std::vector<ImageFeature> Track(const GrayImage& image,
                                          const FeatureFrame* prediction) = 0;

  // Forgets every track: the next image starts with a full detection.
  virtual void Reset() = 0;

  virtual const std::vector<int>& labels() const = 0;  // ascending
  virtual const TrackerCounters& counters() const = 0;
  virtual std::string name() const = 0;  // "dots" or "apriltag"
  // Why the last detection labelled nothing, or "" if it labelled (for the periodic log).
  virtual std::string diagnostics() const = 0;
};

// True if `prediction` may seed the search in `image`: its utime is at most max_age_s older
// than the image's (the estimator stamps a prediction with the exposure time of the image it
// is for, or of the last image it used) and not newer by more than max_age_s either (a
// prediction from the future means the clocks disagree, so it is not trusted).
bool IsPredictionFresh(const FeatureFrame& prediction, const GrayImage& image, double max_age_s);

// The feature with `label` in `frame`, or nullptr.
const ImageFeature* FindFeature(const FeatureFrame& frame, int label);

// The IMAGE_FEATURES frame for `image`: its utime and seq, the given publish time, and the
// features as the tracker returned them.
FeatureFrame MakeFeatureFrame(const GrayImage& image, std::vector<ImageFeature> features,
                              int64_t publish_utime);

// Labels sorted ascending; throws std::invalid_argument on an empty list or a repeated label.
std::vector<int> SortedUniqueLabels(const std::vector<int>& labels);

}  // namespace pbvs
