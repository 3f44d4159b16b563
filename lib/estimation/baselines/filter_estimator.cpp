#include "estimation/baselines/filter_estimator.h"

#include <optional>
#include <stdexcept>
#include <utility>

#include "estimation/core/view_checks.h"

namespace pbvs {

FilterEstimator::FilterEstimator(std::string who, const PinholeCamera& camera,
                                 const TargetLayout& layout, const Pose& X_EC,
                                 const EstimatorOptions& options)
    : camera_(camera),
      layout_(layout),
      X_EC_(X_EC),
      options_(options),
      who_(std::move(who)),
      start_(camera, layout, X_EC, StartOptionsOf(options)) {
  options.Validate();
}

EstimatorFrameReport FilterEstimator::ProcessFrame(const View& view) {
  CheckView(who_, layout_, view, has_frame_, last_utime_);
  EstimatorFrameReport report;
  has_frame_ = true;
  if (!initialized()) {
    last_utime_ = view.utime;
    if (const std::optional<StartEstimate> start = start_.Offer(view)) {
      InitializeFilter(*start);
      tracking_.Start(view.utime);
      previous_X_BE_ = view.X_BE;
      report.initialized_now = true;
    }
    return report;
  }
  const double dt = 1e-6 * static_cast<double>(view.utime - last_utime_);
  last_utime_ = view.utime;
  PoseUpdateResult update;
  bool numeric_failure = false;
  try {
    update = StepFilter(dt, view.X_BE.inverse() * previous_X_BE_, view);
  } catch (const std::domain_error&) {
    numeric_failure = true;  // gimbal lock in the ego-motion transition
  }
  previous_X_BE_ = view.X_BE;
  if (numeric_failure || !FilterFinite()) {
    Reset();
    report.reset_non_finite = true;
    return report;
  }
  ReportPoseUpdate(update, &report);
  tracking_.Frame(view.utime, update.updated, options_.lost_timeout);
  return report;
}

void FilterEstimator::StartFrom(const StartEstimate& start, const View& view) {
  ValidateStart(layout_, start);
  CheckStartView(who_, view, has_frame_, last_utime_);
  Reset();
  has_frame_ = true;
  last_utime_ = view.utime;
  InitializeFilter(start);
  tracking_.Start(view.utime);
  previous_X_BE_ = view.X_BE;
}

void FilterEstimator::Reset() {
  ResetFilter();
  start_.Reset();
  tracking_.Reset();
}

}  // namespace pbvs
