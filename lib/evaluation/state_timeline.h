#pragma once
// The story of a run from its PBVS_STATUS and TARGET_MODEL messages: the controller's states
// in order with when each began and how long it lasted (and the reason it gave), the HOLDs
// with their reasons and durations, when CONVERGED first came, and what the model EKF did
// (updates, and skips by reason). Times are s since the run's t = 0 (RunEvaluation's
// start_utime, the first image).

#include <cstdint>
#include <string>
#include <vector>

#include "lcm_bridge/bus_types.h"

namespace pbvs {

struct StateSpan {
  std::string mode;     // ServoMode name, e.g. "EXCITE"
  std::string reason;   // ServoReason name of the span's first status ("NONE" if none)
  std::string message;  // its first status's message
  double start_s = 0.0;
  double end_s = 0.0;   // the next span's start, or the last status's time
  int64_t statuses = 0;  // PBVS_STATUS messages in the span
  double duration_s() const { return end_s - start_s; }
};

struct ModelActivity {
  int updates = 0;  // model EKF updates (the last TARGET_MODEL's count)
  int skips_feature_missing = 0;
  int skips_low_parallax = 0;
  int skips_degenerate = 0;
  std::string last_skip_reason;
  int versions = 0;  // model versions published
  int skips() const { return skips_feature_missing + skips_low_parallax + skips_degenerate; }
};

struct StateTimeline {
  std::vector<StateSpan> spans;  // in time order, one per change of mode
  double time_to_converged_s = -1.0;  // first CONVERGED, -1 if never
  std::vector<StateSpan> holds;  // the HOLD spans
  double hold_total_s = 0.0;
  ModelActivity model;
};

// statuses in log order (as BusLog holds them); start_utime is t = 0. A status whose utime
// goes back in time is placed at its own stamp (the log's order is kept).
StateTimeline BuildStateTimeline(const std::vector<ServoStatus>& statuses,
                                 const std::vector<ModelEstimate>& models, double start_utime);

}  // namespace pbvs
