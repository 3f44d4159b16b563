#include "evaluation/bus_log.h"

#include <algorithm>

#include <filesystem>
#include <functional>
#include <stdexcept>

#include "bus/bus_gate.h"
#include "bus/log_reader.h"
#include "lcm_bridge/feature_translators.h"
#include "lcm_bridge/image_translators.h"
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
#include "lcm_bridge/channels.h"

namespace pbvs {
namespace {

// Why an event was refused, with its kind, for the channel's counts.
struct Refused : std::invalid_argument {
  Refused(BusRefusal kind, const std::string& what) : std::invalid_argument(what), kind(kind) {}
  BusRefusal kind;
};

template <typename Message>
Message Admit(BusGate* gate, const LogRecord& event) {
  Admission<Message> admission =
      gate->Admit<Message>(event.channel, event.data.data(), event.data.size(), event.timestamp);
  if (!admission) throw Refused(admission.refusal, admission.reason);
  return std::move(*admission.message);
}

// Decodes one event into `out`, returning the message utime.
template <typename Message, typename Value>
int64_t DecodeInto(BusGate* gate, const LogRecord& event, std::vector<Value>* out) {
  const Message message = Admit<Message>(gate, event);
  try {
    out->push_back(FromLcm(message));
  } catch (const std::invalid_argument& e) {
    gate->CountInvalid(event.channel, e.what());  // nor does its stream become the followed one
    throw Refused(BusRefusal::kInvalid, e.what());
  }
  return message.utime;
}

int64_t DecodeImageHeader(BusGate* gate, const LogRecord& event, std::vector<ImageHeader>* out) {
  const image_t message = Admit<image_t>(gate, event);
  try {
    FromLcm(message);  // validates size against width x height
  } catch (const std::invalid_argument& e) {
    gate->CountInvalid(event.channel, e.what());
    throw Refused(BusRefusal::kInvalid, e.what());
  }
  out->push_back({message.utime, message.seq, message.width, message.height});
  return message.utime;
}

}  // namespace

double ChannelRecord::LossRate() const {
  return sequence_span > 0 ? static_cast<double>(sequence_lost) / static_cast<double>(sequence_span)
                           : 0.0;
}

double ChannelRecord::Rate() const {
  // Receive times: message utimes need not be monotonic (e.g. a status repeating the utime
  // of the pose it acted on).
  if (receive_utime.size() < 2) return 0.0;
  const double span = 1e-6 * static_cast<double>(receive_utime.back() - receive_utime.front());
  return span > 0.0 ? static_cast<double>(receive_utime.size() - 1) / span : 0.0;
}

namespace {

// Per channel and publisher stream, the auth_t sequence numbers seen: every project message
// ends with auth_t {source, stream_id, sequence, mac[32]}, so stream_id and sequence are the
// 16 bytes before the last 32 (big-endian int64, LCM's encoding).
class SequenceCounts {
 public:
  void Add(const LogRecord& event) {
    if (event.data.size() < 48) return;
    const uint8_t* tail = event.data.data() + event.data.size() - 48;
    const int64_t stream = BigEndian(tail);
    const int64_t sequence = BigEndian(tail + 8);
    if (sequence <= 0) return;
    Stream& s = streams_[event.channel][stream];
    if (s.count == 0) {
      s.first = s.last_max = sequence;
    } else if (sequence < s.last_max) {
      ++s.reordered;
    }
    s.first = std::min(s.first, sequence);
    s.last_max = std::max(s.last_max, sequence);
    ++s.count;
  }
  void Fill(std::map<std::string, ChannelRecord>* channels) const {
    for (const auto& [channel, streams] : streams_) {
      ChannelRecord& record = (*channels)[channel];
      for (const auto& [id, s] : streams) {
        const int64_t span = s.last_max - s.first + 1;
        record.sequence_span += span;
        record.sequence_lost += std::max<int64_t>(0, span - s.count);
        record.sequence_reordered += s.reordered;
      }
    }
  }

 private:
  struct Stream {
    int64_t first = 0, last_max = 0, count = 0, reordered = 0;
  };
  static int64_t BigEndian(const uint8_t* p) {
    uint64_t v = 0;
    for (int k = 0; k < 8; ++k) v = (v << 8) | p[k];
    return static_cast<int64_t>(v);
  }
  std::map<std::string, std::map<int64_t, Stream>> streams_;
};

}  // namespace

BusLog ReadBusLog(const std::string& path, const BusLogOptions& options) {
  LogReader file(path);
  BusLog log;
  std::optional<BusKey> key = options.key;
  if (!key && options.look_for_key_beside_log) {
    const std::filesystem::path beside = std::filesystem::path(path).parent_path() / "bus.key";
    if (std::filesystem::exists(beside)) key = LoadBusKey(beside.string());
  }
  BusGateOptions gate_options;
  gate_options.require_authentication = key.has_value();
  log.authenticated = key.has_value();
  BusGate gate(gate_options, key);
  BusGate* g = &gate;
  using Decoder = std::function<int64_t(const LogRecord&)>;
  const std::map<std::string, Decoder> decoders = {
      {kRobotStatusChannel,
       [&](const LogRecord& e) { return DecodeInto<robot_status_t>(g, e, &log.robot_status); }},
      {kRobotCommandChannel,
       [&](const LogRecord& e) { return DecodeInto<robot_command_t>(g, e, &log.robot_command); }},
      {kSimRobotTruthChannel,
       [&](const LogRecord& e) { return DecodeInto<sim_robot_truth_t>(g, e, &log.robot_truth); }},
      {kCameraImageChannel, [&](const LogRecord& e) { return DecodeImageHeader(g, e, &log.images); }},
      {kImageFeaturesChannel,
       [&](const LogRecord& e) { return DecodeInto<image_features_t>(g, e, &log.features); }},
      {kFeaturePredictionChannel,
       [&](const LogRecord& e) { return DecodeInto<image_features_t>(g, e, &log.predictions); }},
      {kSimTruthChannel,
       [&](const LogRecord& e) { return DecodeInto<sim_truth_t>(g, e, &log.sim_truth); }},
      {kTargetPoseChannel,
       [&](const LogRecord& e) { return DecodeInto<target_pose_t>(g, e, &log.target_pose); }},
      {kTargetModelChannel,
       [&](const LogRecord& e) { return DecodeInto<target_model_t>(g, e, &log.target_model); }},
      {kServoStatusChannel,
       [&](const LogRecord& e) { return DecodeInto<servo_status_t>(g, e, &log.servo_status); }},
  };
  SequenceCounts sequences;
  LogRecord event;
  while (file.Next(&event)) {
    ChannelRecord& record = log.channels[event.channel];
    ++record.count;
    const auto decoder = decoders.find(event.channel);
    if (decoder == decoders.end()) {
      sequences.Add(event);  // a project channel without a decoder here (PBVS_HEALTH)
      continue;
    }
    try {
      const int64_t utime = decoder->second(event);
      record.receive_utime.push_back(event.timestamp);
      record.message_utime.push_back(utime);
      sequences.Add(event);
    } catch (const Refused& e) {
      // Authentic but behind a later one of its stream: it arrived, reordered on the way.
      if (e.kind == BusRefusal::kReplayed) sequences.Add(event);
      if (record.invalid == 0) record.first_error = e.what();
      ++record.invalid;
      ++record.refusals[ToString(e.kind)];
    }
  }
  log.reader_problems = file.Problems();
  sequences.Fill(&log.channels);
  return log;
}

}  // namespace pbvs
