#pragma once
// The initialisation every online estimator shares, so that they are compared from the same
// start: the rough single-view estimate (section III) on the first view with every feature,
// or the midpoint estimate (section II, eq. 3-9) on the first pair of views whose rays are
// min_parallax apart, the model expressed in the frame of eq. (8).

#include <Eigen/Core>
#include <optional>

#include "camera/pinhole_camera.h"
#include "estimation/core/model_measurement.h"
#include "estimation/init/rough_estimator.h"
#include "geometry/pose.h"
#include "target/target_layout.h"

namespace pbvs {

enum class InitializationMethod { kRough, kMidpoint };

struct StartOptions {
  InitializationMethod method = InitializationMethod::kRough;
  double target_plane_height = 0.0;  // m, z_B of the plane the rough method assumes (a1)
  RoughEstimatorOptions rough;
  double pixel_std = 0.5;                    // px, for the midpoint triangulation's covariance
  double min_parallax = 5.0 * M_PI / 180.0;  // rad, midpoint: the pair's smallest ray angle
  double rough_model_std = 0.02;             // m, prior std of each model coordinate after rough
  double midpoint_model_std = 0.003;         // m, after midpoint
};

struct StartEstimate {
  Eigen::Matrix3Xd points_O;  // the initial model (3 x p)
  Pose X_EO;                  // the initial pose in the frame of the start view
  double model_std = 0.0;     // m, its prior std per model coordinate
  InitializationMethod method = InitializationMethod::kRough;
};

class EstimatorStart {
 public:
  EstimatorStart(const PinholeCamera& camera, const TargetLayout& layout, const Pose& X_EC,
                 const StartOptions& options);

  // Offers the next view: the start estimate once there is one, else nothing (a feature is
  // missing, the view is degenerate, or the midpoint method is still waiting for parallax).
  std::optional<StartEstimate> Offer(const View& view);
  // Forgets the midpoint method's first view.
  void Reset() { anchor_.reset(); }

 private:
  PinholeCamera camera_;
  TargetLayout layout_;
  Pose X_EC_;
  StartOptions options_;
  std::optional<View> anchor_;  // the midpoint method's first view
};

// Every feature of the view is flagged and finite.
bool AllFeaturesFound(const View& view);

// Throws std::invalid_argument unless `start` has p finite points and a model_std > 0.
void ValidateStart(const TargetLayout& layout, const StartEstimate& start);

}  // namespace pbvs
