#pragma once
// A recorded LCM log (lcm-logger) decoded into library types, channel by channel, with the
// receive times and counts needed for rates, drops and latencies. The file is read with every
// length bounded (bus/log_reader.h) and every message passes a bus gate (bus/bus_gate.h:
// bounds, stamps against the logger's receive time, one publisher per channel; its MAC too
// when the run's key is at hand) and the translator's checks. Messages that fail are counted
// per channel, never dropped silently.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bus/bus_key.h"
#include "lcm_bridge/bus_types.h"

namespace pbvs {

struct ChannelRecord {
  int64_t count = 0;                   // events on the channel
  int64_t invalid = 0;                 // events that did not decode or validate
  std::vector<int64_t> receive_utime;  // logger receive time of each valid event
  std::vector<int64_t> message_utime;  // the message's own utime
  std::string first_error;             // why the first invalid event was refused
  std::map<std::string, int64_t> refusals;  // invalid events by kind (BusRefusal names)
  // From the auth_t sequence numbers of the valid events (and of the authentic ones the
  // gate refused as replayed: behind a later one), per publisher stream: the messages its
  // numbers say were sent between the first and last recorded, how many of those never
  // arrived, and how many arrived after a later one (reordered on the way: a live receiver's
  // gate refuses those too, so for it they are lost as well).
  int64_t sequence_span = 0;
  int64_t sequence_lost = 0;
  int64_t sequence_reordered = 0;
  // Lost as a fraction of the span, 0 if there is none.
  double LossRate() const;
  // Events per second over the span of the valid events' receive times.
  double Rate() const;
};

// An image as logged: its header only (pixels are not kept).
struct ImageHeader {
  int64_t utime = 0;
  int64_t seq = 0;
  int width = 0;
  int height = 0;
};

struct BusLog {
  std::map<std::string, ChannelRecord> channels;
  std::vector<RobotStatus> robot_status;    // ROBOT_STATUS
  std::vector<RobotCommand> robot_command;  // ROBOT_COMMAND
  std::vector<SimRobotTruth> robot_truth;   // SIM_ROBOT_TRUTH
  std::vector<ImageHeader> images;          // CAMERA_IMAGE
  std::vector<FeatureFrame> features;       // IMAGE_FEATURES
  std::vector<FeatureFrame> predictions;    // FEATURE_PREDICTION
  std::vector<SimTruth> sim_truth;          // SIM_TRUTH
  std::vector<PoseEstimate> target_pose;    // TARGET_POSE
  std::vector<ModelEstimate> target_model;  // TARGET_MODEL
  std::vector<ServoStatus> servo_status;    // PBVS_STATUS
  std::string reader_problems;  // damaged parts of the file the reader skipped, "" if none
  bool authenticated = false;   // MACs were checked (the run's key was at hand)
};

struct BusLogOptions {
  // The run's bus key: MACs are checked. Default: bus.key beside the log if it exists, else
  // no MAC check (bounds, stamps and streams are checked all the same).
  std::optional<BusKey> key;
  bool look_for_key_beside_log = true;
};

// Reads the whole log. Throws std::runtime_error if the file cannot be opened. Unknown
// channels are counted in `channels` but not decoded.
BusLog ReadBusLog(const std::string& path, const BusLogOptions& options = {});

}  // namespace pbvs
