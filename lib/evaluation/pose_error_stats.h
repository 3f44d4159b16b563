#pragma once
// The estimator's pose against the simulator's truth over a time window of a recorded run,
// summarised: RMS and largest translation and rotation errors of the TRACKING poses, and how
// many poses were published in each status.

#include <cstdint>

#include "evaluation/bus_log.h"

namespace pbvs {

struct PoseErrorStats {
  int tracking = 0;                // TRACKING poses from `after_s` on
  int compared = 0;                // ... with a SIM_TRUTH of the same image
  int initialising = 0;            // INITIALISING poses from `after_s` on
  int lost = 0;                    // LOST poses from `after_s` on
  double translation_rms_m = 0.0;  // of |p_EO error|
  double translation_max_m = 0.0;
  // Of the rotation angle of R_EO_estimated^T R_EO_true (one number per pose, no rpy
  // singularity).
  double rotation_rms_rad = 0.0;
  double rotation_max_rad = 0.0;
};

// Poses with utime >= the first image's (else the first pose's) utime + after_s.
PoseErrorStats EvaluatePoseErrors(const BusLog& log, double after_s);

}  // namespace pbvs
