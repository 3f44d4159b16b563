#include "evaluation/state_timeline.h"

#include <algorithm>

#include "lcm_bridge/bus_names.h"

namespace pbvs {

StateTimeline BuildStateTimeline(const std::vector<ServoStatus>& statuses,
                                 const std::vector<ModelEstimate>& models, double start_utime) {
  StateTimeline timeline;
  for (const ServoStatus& status : statuses) {
    // The publish time: when the controller was in this state (utime is the pose it used).
    const double t = 1e-6 * (static_cast<double>(status.publish_utime) - start_utime);
    const std::string mode = ToString(status.mode);
    if (timeline.spans.empty() || timeline.spans.back().mode != mode) {
      if (!timeline.spans.empty()) timeline.spans.back().end_s = t;
      timeline.spans.push_back({mode, ToString(status.reason), status.message, t, t, 0});
    }
    StateSpan& span = timeline.spans.back();
    span.end_s = std::max(span.end_s, t);
    ++span.statuses;
    if (status.mode == ServoMode::kConverged && timeline.time_to_converged_s < 0.0) {
      timeline.time_to_converged_s = t;
    }
  }
  for (const StateSpan& span : timeline.spans) {
    if (span.mode == ToString(ServoMode::kHold)) {
      timeline.holds.push_back(span);
      timeline.hold_total_s += span.duration_s();
    }
  }
  if (!models.empty()) {
    const ModelEstimate& last = models.back();
    timeline.model.updates = last.update_count;
    timeline.model.skips_feature_missing = last.skips_feature_missing;
    timeline.model.skips_low_parallax = last.skips_low_parallax;
    timeline.model.skips_degenerate = last.skips_degenerate;
    timeline.model.last_skip_reason = last.last_skip_reason;
    int previous = -1;
    for (const ModelEstimate& model : models) {
      if (model.model_version != previous) ++timeline.model.versions;
      previous = model.model_version;
    }
  }
  return timeline;
}

}  // namespace pbvs
