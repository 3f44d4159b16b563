#include "evaluation/bus_log.h"

#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <stdexcept>

#include "lcm_bridge/feature_translators.h"
#include "lcm_bridge/image_translators.h"
#include "lcm_bridge/lcm_codec.h"
#include "lcm_bridge/robot_translators.h"
#include "lcm_bridge/servo_translators.h"
#include "lcm_bridge/sim_translators.h"
#include "lcm_bridge/target_translators.h"
#include "pbvs/image_features_t.hpp"
#include "pbvs/image_t.hpp"
#include "pbvs/robot_command_t.hpp"
#include "pbvs/robot_status_t.hpp"
#include "pbvs/servo_status_t.hpp"
#include "pbvs/sim_robot_truth_t.hpp"
#include "pbvs/sim_truth_t.hpp"
#include "pbvs/target_model_t.hpp"
#include "pbvs/target_pose_t.hpp"

namespace pbvs {
namespace {

// Decodes one event into `out`, returning the message utime.
template <typename Message, typename Value>
int64_t DecodeInto(const lcm::LogEvent& event, std::vector<Value>* out) {
  const Message message = DecodeLcm<Message>(event.data, static_cast<size_t>(event.datalen));
  out->push_back(FromLcm(message));
  return message.utime;
}

int64_t DecodeImageHeader(const lcm::LogEvent& event, std::vector<ImageHeader>* out) {
  const image_t message = DecodeLcm<image_t>(event.data, static_cast<size_t>(event.datalen));
  FromLcm(message);  // validates size against width x height
  out->push_back({message.utime, message.seq, message.width, message.height});
  return message.utime;
}

}  // namespace

double ChannelRecord::Rate() const {
  // Receive times: message utimes need not be monotonic (e.g. a status repeating the utime
  // of the pose it acted on).
  if (receive_utime.size() < 2) return 0.0;
  const double span = 1e-6 * static_cast<double>(receive_utime.back() - receive_utime.front());
  return span > 0.0 ? static_cast<double>(receive_utime.size() - 1) / span : 0.0;
}

BusLog ReadBusLog(const std::string& path) {
  lcm::LogFile file(path, "r");
  if (!file.good()) {
    throw std::runtime_error("cannot open LCM log '" + path +
                             "': expected a file written by "
                             "lcm-logger");
  }
  BusLog log;
  using Decoder = std::function<int64_t(const lcm::LogEvent&)>;
  const std::map<std::string, Decoder> decoders = {
      {"ROBOT_STATUS",
       [&](const lcm::LogEvent& e) { return DecodeInto<robot_status_t>(e, &log.robot_status); }},
      {"ROBOT_COMMAND",
       [&](const lcm::LogEvent& e) { return DecodeInto<robot_command_t>(e, &log.robot_command); }},
      {"SIM_ROBOT_TRUTH",
       [&](const lcm::LogEvent& e) { return DecodeInto<sim_robot_truth_t>(e, &log.robot_truth); }},
      {"CAMERA_IMAGE", [&](const lcm::LogEvent& e) { return DecodeImageHeader(e, &log.images); }},
      {"IMAGE_FEATURES",
       [&](const lcm::LogEvent& e) { return DecodeInto<image_features_t>(e, &log.features); }},
      {"FEATURE_PREDICTION",
       [&](const lcm::LogEvent& e) { return DecodeInto<image_features_t>(e, &log.predictions); }},
      {"SIM_TRUTH",
       [&](const lcm::LogEvent& e) { return DecodeInto<sim_truth_t>(e, &log.sim_truth); }},
      {"TARGET_POSE",
       [&](const lcm::LogEvent& e) { return DecodeInto<target_pose_t>(e, &log.target_pose); }},
      {"TARGET_MODEL",
       [&](const lcm::LogEvent& e) { return DecodeInto<target_model_t>(e, &log.target_model); }},
      {"PBVS_STATUS",
       [&](const lcm::LogEvent& e) { return DecodeInto<servo_status_t>(e, &log.servo_status); }},
  };
  while (const lcm::LogEvent* event = file.readNextEvent()) {
    ChannelRecord& record = log.channels[event->channel];
    ++record.count;
    const auto decoder = decoders.find(event->channel);
    if (decoder == decoders.end()) continue;
    try {
      const int64_t utime = decoder->second(*event);
      record.receive_utime.push_back(event->timestamp);
      record.message_utime.push_back(utime);
    } catch (const std::exception& e) {
      if (record.invalid == 0) record.first_error = e.what();
      ++record.invalid;
    }
  }
  return log;
}

}  // namespace pbvs
