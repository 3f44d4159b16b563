#pragma once
// Re-runs the estimator node on a recorded log (lcm-logger): its ROBOT_STATUS and
// IMAGE_FEATURES events, in log order, through the same EstimatorBus as the live process, as
// fast as possible and deterministically. The node's clock is the log: before each event the
// node is ticked at the event's timestamp (the logger's receive time), so frame waits expire
// as they would have live, and every output is stamped publish_utime = that timestamp and
// written with it as its event timestamp. The wall clock is never read: two replays of one
// log write byte-identical output.

#include <cstdint>
#include <string>

#include "estimator_node/estimator_bus.h"

namespace pbvs {

struct ReplayOptions {
  // Also copy every input event except the estimator's own channels (TARGET_*,
  // FEATURE_PREDICTION of the recorded run) to the output, so it is a complete log of the
  // re-run (for the evaluation tools).
  bool copy_inputs = false;
};

struct ReplaySummary {
  int64_t events_read = 0;
  int64_t robot_status_events = 0;
  int64_t image_features_events = 0;
  int64_t events_copied = 0;
  int64_t events_written = 0;   // estimator outputs
  int64_t first_timestamp = 0;  // us, log time of the first and last event read
  int64_t last_timestamp = 0;
  std::string log_problems;  // what the bounded reader skipped (bus/log_reader.h), "" if none
};

// Replays `input_path` through `bus` into a new log at `output_path` (overwritten). The
// input is read with every length bounded (bus/log_reader.h): damaged events are skipped and
// reported in the summary. The bus's PBVS_HEALTH reports are not written. Throws
// std::runtime_error if a file cannot be opened or written.
ReplaySummary ReplayLog(const std::string& input_path, const std::string& output_path,
                        EstimatorBus* bus, const ReplayOptions& options = {});

std::string DescribeReplay(const ReplaySummary& summary);

}  // namespace pbvs
