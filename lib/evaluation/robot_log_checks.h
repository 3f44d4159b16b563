#pragma once
// The robot's side of a recorded run: the ROBOT_STATUS and SIM_ROBOT_TRUTH traffic of a log
// (rates, gaps, the driver's final counters and mode, the encoders against the truth at equal
// utime) and checks of it against expectations. pbvs_check_robot_log prints and checks it;
// it answers "did the driver behave?" for any recorded run.

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "evaluation/bus_log.h"

namespace pbvs {

// One channel's messages by their utime.
struct MessageStream {
  int64_t count = 0;
  int64_t first_utime = 0;
  int64_t last_utime = 0;
  int64_t max_gap_utime = 0;
  void Add(int64_t utime);
  double RateHz() const;  // from the first to the last utime; 0 below two messages
};

struct RobotTraffic {
  MessageStream status;  // ROBOT_STATUS
  MessageStream truth;   // SIM_ROBOT_TRUTH
  std::optional<RobotStatus> last_status;
  int32_t fault_flags_seen = 0;  // every ROBOT_STATUS's flags, or'ed
  // |status position - truth position| at equal utime, over the pairs found.
  int64_t encoder_pairs = 0;
  double max_encoder_error_rad = 0.0;
  // Messages the reader refused on the two channels, and the first reason of each.
  int64_t refused = 0;
  std::vector<std::string> refusals;
  std::string reader_problems;  // BusLog::reader_problems: a damaged log
};
RobotTraffic SummarizeRobotTraffic(const BusLog& log);

// "idle", "holding", "tracking", "fault".
const char* RobotModeName(RobotMode mode);

// What a run should show; an unset field is not checked.
struct RobotLogExpectations {
  std::optional<double> status_rate_hz;  // ROBOT_STATUS rate within rate_tolerance of it
  std::optional<double> truth_rate_hz;   // SIM_ROBOT_TRUTH likewise
  double rate_tolerance = 0.1;           // relative
  // Final counters at least these; for rejected, stale, unauthenticated and foreign (> 0)
  // also their fault flag in some ROBOT_STATUS.
  std::optional<int64_t> min_received, min_rejected, min_stale, min_unauthenticated, min_foreign;
  std::optional<std::string> final_mode;  // RobotModeName of the last ROBOT_STATUS
  std::optional<std::vector<double>> final_position;  // rad, the last measured joints ...
  double position_tolerance = 1e-3;                    // ... within this
  std::optional<double> max_encoder_error_rad;        // at equal utime, over >= 1 pair
};

// The failed expectations, each saying what was expected and what was received; a refused
// message on the two channels is always one.
std::vector<std::string> CheckRobotTraffic(const RobotTraffic& traffic,
                                           const RobotLogExpectations& expected);

// The summary: each channel's count, rate and largest gap, the final status, the encoders.
void WriteRobotTraffic(const RobotTraffic& traffic, std::ostream& out);

}  // namespace pbvs
