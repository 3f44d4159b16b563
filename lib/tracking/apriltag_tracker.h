#pragma once
// The `apriltag` front-end: one tag36h11 AprilTag per feature (ViSP's vpDetectorAprilTag),
// tag ID = feature label, feature point = the tag's centre. Every image is detected in full,
// so there is no track to lose and no label to guess: an ID seen once is its label, an ID
// seen twice (or not at all) is reported not found, IDs not configured are ignored.
//
// The centre is by default the intersection of the tag's corner diagonals. Under perspective
// that is exactly the image of the tag's centre (a homography maps the square's diagonals
// to the quad's), and it uses the four refined corners directly.

#include <memory>
#include <string>
#include <vector>

#include "tracking/feature_tracker.h"

namespace pbvs {

enum class TagCentreMethod {
  kDiagonals,  // intersection of the corner diagonals
  kDetector,   // the detector's own centre (vpDetectorBase::getCog)
};

struct AprilTagTrackerOptions {
  // Quads are found on an image decimated by this factor (1 = full resolution): faster, and
  // with refine_edges the corners are still fitted on the full-resolution image.
  double quad_decimate = 2.0;
  double quad_sigma = 0.0;  // Gaussian blur before the quad search (pixels), 0 = none
  int num_threads = 1;
  bool refine_edges = true;  // fit the quad edges on the full-resolution gradient
  double decode_sharpening = 0.25;
  TagCentreMethod centre = TagCentreMethod::kDiagonals;

  // Throws std::invalid_argument("AprilTagTrackerOptions.x: expected ..., received ...").
  void Validate() const;
};

class AprilTagTracker : public FeatureTracker {
 public:
  // `labels` are the tag IDs to report (tag36h11 has IDs 0 to 586). Throws
  // std::invalid_argument on invalid options or labels.
  AprilTagTracker(const std::vector<int>& labels, const AprilTagTrackerOptions& options);
  ~AprilTagTracker() override;
  AprilTagTracker(const AprilTagTracker&) = delete;
  AprilTagTracker& operator=(const AprilTagTracker&) = delete;

  // The prediction is not used: a full-image detection per frame fits the time budget.
  std::vector<ImageFeature> Track(const GrayImage& image, const FeatureFrame* prediction) override;
  void Reset() override;
  const std::vector<int>& labels() const override;
  const TrackerCounters& counters() const override;
  std::string name() const override { return "apriltag"; }
  std::string diagnostics() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The intersection of the diagonals corner0-corner2 and corner1-corner3 of a quad (corners in
// order around it). Returns false if the diagonals are (nearly) parallel.
bool QuadDiagonalIntersection(const Vector2& corner0, const Vector2& corner1,
                              const Vector2& corner2, const Vector2& corner3, Vector2* centre);

}  // namespace pbvs
