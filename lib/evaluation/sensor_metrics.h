#pragma once
// How well the sensors and the tracker did against the simulator's truth: tracked feature
// positions against SIM_TRUTH's true pixel positions, and encoders against true joints.

#include <map>
#include <vector>

#include "lcm_bridge/bus_types.h"

namespace pbvs {

struct TrackingAccuracy {
  int frames_matched = 0;     // IMAGE_FEATURES frames with a SIM_TRUTH of the same utime
  int frames_unmatched = 0;   // ... without one
  int features_compared = 0;  // found features with a visible true position
  double rms_px = 0.0;        // over every compared feature
  double max_px = 0.0;
  int label_swaps = 0;        // found features nearer another label's truth than their own
  int missed = 0;             // truth visible (with margin) but reported not found
  int found_not_visible = 0;  // reported found though the truth is outside the image
  std::map<int, double> rms_px_per_label;
};

// Features at least `edge_margin_px` inside the image count as visible for `missed`.
TrackingAccuracy EvaluateTracking(const std::vector<FeatureFrame>& features,
                                  const std::vector<SimTruth>& truth, int image_width,
                                  int image_height, double edge_margin_px = 20.0);

struct EncoderAccuracy {
  int samples = 0;       // statuses with truth on both sides in time
  double rms_rad = 0.0;  // over all joints
  double max_rad = 0.0;
};

// ROBOT_STATUS positions against SIM_ROBOT_TRUTH interpolated at each status utime.
EncoderAccuracy EvaluateEncoders(const std::vector<RobotStatus>& status,
                                 const std::vector<SimRobotTruth>& truth);

}  // namespace pbvs
