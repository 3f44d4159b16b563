#pragma once
// The `dots` front-end: dark round dots on a light plate, tracked with ViSP's vpDot2.
//
// - Detection (at start, and whenever a label is missing and no prediction finds it): all
//   dark blobs of the image (dot_detection.h); exactly one blob per configured label must
//   pass the shape checks, and the blobs are labelled by area rank: the k-th smallest area
//   gets the label of the k-th smallest configured dot diameter. If the count is wrong or two
//   consecutive areas are closer than area_ratio_threshold, nothing is labelled (a missing
//   label costs the estimator one measurement; a wrong one corrupts its model).
// - Tracking: vpDot2::track from the last position, or from the predicted uv when a fresh
//   prediction is given; the result must stay inside the prediction window (else within
//   max_motion_px), keep its area within max_area_change, and stay clear of the image border.
//   Any failure marks that label not found; a lost label with a prediction is searched in
//   its window before falling back to a full detection.
// - Sub-pixel centre: vpDot2's centroid of the thresholded region, refined by the grey-level
//   weighted centroid (subpixel_centroid.h) unless subpixel_refinement is off.

#include <memory>
#include <string>
#include <vector>

#include "tracking/feature_tracker.h"

namespace pbvs {

struct DotTrackerOptions {
  // Gray level at or below which a pixel is dark at detection; -1 chooses it per detection
  // with Otsu's method. Once a dot is tracked its own threshold is the midpoint of its
  // background and its mean gray level, so lighting may drift.
  int threshold = -1;
  // Detection labels by area rank only if every sorted area is at least this factor above the
  // previous one.
  double area_ratio_threshold = 1.12;
  double min_area_px = 20.0;     // pixels; smaller dark blobs are noise
  double max_area_px = 20000.0;  // pixels; larger ones are not dots (table, shadows)
  // Blob area / bounding-box area; a disc or an axis-aligned ellipse gives pi/4 = 0.785.
  double min_fill_ratio = 0.5;
  double max_aspect_ratio = 3.0;  // bounding box, long side / short side
  // A tracked dot whose area changes by more than this factor between frames is lost. Below
  // area_ratio_threshold, so that a track (e.g. seeded by a wrong prediction) cannot slip
  // onto the dot of the next size: real frame-to-frame changes are a few percent at most.
  double max_area_change = 1.08;
  // Without a prediction, a dot that moves more than this between frames is lost (pixels).
  double max_motion_px = 20.0;
  // Window half size used for a predicted feature that gives none (pixels).
  double default_window_half_size_px = 20.0;
  // A dot whose bounding box comes closer than this to the image border is lost: a clipped
  // dot has a biased centre (pixels).
  int border_margin_px = 2;
  bool subpixel_refinement = true;
  // Largest margin of the refinement window beyond the dot's ellipse (pixels); smaller dots
  // get 0.3 of their radius (at least 1.5 px), so that the window stays on their surround.
  double refine_margin_px = 3.0;
  // Below this dot-to-background contrast a dot is not trusted (gray levels).
  double min_contrast = 20.0;
  // vpDot2 validity checks (ViSP's meaning; 0 disables, 1 is strictest). The shape test
  // samples the dot's ellipse grown by (2 - ellipsoid_shape_precision) for the light surround:
  // 0.8 keeps those samples on a plate 0.25 diameters wider than the dot (the camera sim's)
  // rather than on the table beyond it; a tenth of the 20 samples may fail (noise, clipping).
  double ellipsoid_shape_precision = 0.8;
  double ellipsoid_bad_points_fraction = 0.1;
  double size_precision = 0.65;

  // Throws std::invalid_argument("DotTrackerOptions.x: expected ..., received ...").
  void Validate() const;
};

class DotTracker : public FeatureTracker {
 public:
  // `labels` and `dot_diameters` (m, same order) come from the target config. Throws
  // std::invalid_argument if the options are invalid, the sizes differ, or two diameters are
  // too close for their areas ever to be told apart at area_ratio_threshold.
  DotTracker(const std::vector<int>& labels, const std::vector<double>& dot_diameters,
             const DotTrackerOptions& options);
  ~DotTracker() override;
  DotTracker(const DotTracker&) = delete;
  DotTracker& operator=(const DotTracker&) = delete;

  std::vector<ImageFeature> Track(const GrayImage& image, const FeatureFrame* prediction) override;
  void Reset() override;
  const std::vector<int>& labels() const override;
  const TrackerCounters& counters() const override;
  std::string name() const override { return "dots"; }
  std::string diagnostics() const override;

  const DotTrackerOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pbvs
