#include "estimation/init/estimator_start.h"

#include <sstream>
#include <stdexcept>
#include <string>

#include "target/target_frame.h"

namespace pbvs {

bool AllFeaturesFound(const View& view) {
  for (size_t j = 0; j < view.found.size(); ++j) {
    if (!view.found[j] || !view.uv_px.col(j).allFinite()) return false;
  }
  return true;
}

void ValidateStart(const TargetLayout& layout, const StartEstimate& start) {
  if (start.points_O.cols() != layout.num_points() || !start.points_O.allFinite() ||
      !start.X_EO.matrix().allFinite() || !(start.model_std > 0.0)) {
    std::ostringstream msg;
    msg << "estimator start: expected " << layout.num_points()
        << " finite points, a finite pose and a model_std > 0, received " << start.points_O.cols()
        << " points"
        << (start.points_O.allFinite() && start.X_EO.matrix().allFinite() ? "" : " (not finite)")
        << " and model_std " << start.model_std;
    throw std::invalid_argument(msg.str());
  }
}

EstimatorStart::EstimatorStart(const PinholeCamera& camera, const TargetLayout& layout,
                               const Pose& X_EC, const StartOptions& options)
    : camera_(camera), layout_(layout), X_EC_(X_EC), options_(options) {}

std::optional<StartEstimate> EstimatorStart::Offer(const View& view) {
  if (!AllFeaturesFound(view)) return std::nullopt;
  if (options_.method == InitializationMethod::kRough) {
    try {
      const double depth = TablePlaneDepth(view.X_BE * X_EC_, options_.target_plane_height);
      const RoughEstimate rough =
          EstimateRough(camera_, layout_, view.uv_px, X_EC_, depth, options_.rough);
      return StartEstimate{rough.points_O, rough.X_EO, options_.rough_model_std,
                           InitializationMethod::kRough};
    } catch (const std::domain_error&) {
      return std::nullopt;  // degenerate view: wait for a better one
    }
  }
  if (!anchor_) {
    anchor_ = view;
    return std::nullopt;
  }
  ModelMeasurement measurement;
  ModelSkip skip;
  if (!BuildModelMeasurement(camera_, layout_, X_EC_, *anchor_, view,
                             {options_.pixel_std, options_.min_parallax}, &measurement, &skip)) {
    return std::nullopt;  // not far enough apart yet (or degenerate): try the next view
  }
  // The midpoint model (eq. 9) in the frame of eq. (8); every point is in.
  const TargetFrame frame = EstablishTargetFrame(layout_, measurement.points_E);
  anchor_.reset();
  return StartEstimate{frame.points_O, frame.X_AO, options_.midpoint_model_std,
                       InitializationMethod::kMidpoint};
}

}  // namespace pbvs
