#pragma once
// The estimator node at the bus boundary: raw LCM message bytes in (ROBOT_STATUS,
// IMAGE_FEATURES), encoded messages out (TARGET_MODEL, TARGET_POSE, FEATURE_PREDICTION).
// Decoding and validation (lcm_bridge FromLcm) happen here, so that a malformed message is
// counted and reported (rate-limited), never fatal; the live process hands it what LCM
// receives and the replay what the log holds, so both go through exactly the same code.
// No network: LCM's own transport stays in app/estimator_main.cpp.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "estimator_node/estimator_node.h"
#include "estimator_node/throttled_log.h"

namespace pbvs {

inline constexpr char kRobotStatusChannel[] = "ROBOT_STATUS";
inline constexpr char kImageFeaturesChannel[] = "IMAGE_FEATURES";
inline constexpr char kTargetPoseChannel[] = "TARGET_POSE";
inline constexpr char kTargetModelChannel[] = "TARGET_MODEL";
inline constexpr char kFeaturePredictionChannel[] = "FEATURE_PREDICTION";

// One message to publish: its channel and wire bytes.
struct BusEvent {
  std::string channel;
  std::vector<uint8_t> data;
};

struct EstimatorBusCounters {
  int64_t robot_status_invalid = 0;  // did not decode or failed FromLcm's checks
  int64_t image_features_invalid = 0;
  int64_t other_channels = 0;   // messages on channels the estimator does not read
  int64_t encode_failures = 0;  // outgoing messages ToLcm refused (not published)
};

class EstimatorBus {
 public:
  // `node` must outlive the bus. With a log, the node's events go to it: state changes
  // (initialised, re-initialised, status) as plain lines, repeated problems rate-limited.
  EstimatorBus(EstimatorNode* node, ThrottledLog* log);

  // One received message; now_utime is the caller's clock (see estimator_node.h).
  std::vector<BusEvent> OnMessage(const std::string& channel, const void* data, size_t size,
                                  int64_t now_utime);
  std::vector<BusEvent> OnTick(int64_t now_utime);
  std::vector<BusEvent> Flush(int64_t now_utime);

  const EstimatorBusCounters& counters() const { return counters_; }
  const EstimatorNode& node() const { return *node_; }

  // The channels the estimator reads / writes.
  static bool IsInputChannel(const std::string& channel);
  static bool IsOutputChannel(const std::string& channel);

 private:
  std::vector<BusEvent> Encode(std::vector<EstimatorNodeMessage> messages, int64_t now_utime);
  void Warn(const std::string& kind, const std::string& what, int64_t now_utime);

  EstimatorNode* node_;
  ThrottledLog* log_;
  EstimatorBusCounters counters_;
};

}  // namespace pbvs
