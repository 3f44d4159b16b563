#include "bus/message_fuzzer.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "lcm_bridge/channels.h"
#include "pbvs/image_features_t.hpp"
#include "pbvs/image_t.hpp"
#include "pbvs/process_health_t.hpp"
#include "pbvs/robot_command_t.hpp"
#include "pbvs/robot_status_t.hpp"
#include "pbvs/servo_status_t.hpp"
#include "pbvs/sim_robot_truth_t.hpp"
#include "pbvs/sim_truth_t.hpp"
#include "pbvs/target_model_t.hpp"
#include "pbvs/target_pose_t.hpp"

namespace pbvs {
namespace {

constexpr int kJoints = 5;
constexpr int kFeatures = 5;
constexpr int64_t kHourUtime = 3600LL * 1000000LL;

template <typename Message>
WireTemplate Made(const std::string& channel, const Message& message, MessageSigner* signer) {
  WireTemplate t;
  t.channel = channel;
  t.bytes = signer->Encode(channel, message);
  // A template never carries a valid MAC: only the mutations meant to be sealed get one.
  std::fill(t.bytes.end() - static_cast<std::ptrdiff_t>(kAuthMacBytes), t.bytes.end(), uint8_t{0});
  CheckWire<Message>(t.bytes.data(), t.bytes.size(), WireLimits(), &t.layout);
  return t;
}

robot_command_t Command(int64_t now_utime) {
  robot_command_t m{};
  m.utime = now_utime;
  m.source_utime = now_utime;
  m.num_joints = kJoints;
  m.position.assign(kJoints, 0.0);
  m.velocity.assign(kJoints, 0.0);
  return m;
}

robot_status_t Status(int64_t now_utime) {
  robot_status_t m{};
  m.utime = now_utime;
  m.num_joints = kJoints;
  m.position = m.velocity = m.commanded_position = std::vector<double>(kJoints, 0.1);
  m.mode = robot_status_t::MODE_HOLDING;
  m.command_source = "pbvs_fuzz";
  return m;
}

image_t Image(int64_t now_utime) {
  image_t m{};
  m.utime = now_utime;
  m.width = 64;
  m.height = 48;
  m.row_stride = 64;
  m.pixel_format = image_t::PIXEL_FORMAT_GRAY8;
  m.size = 64 * 48;
  m.data.assign(static_cast<std::size_t>(m.size), 128);
  return m;
}

image_features_t Features(int64_t now_utime) {
  image_features_t m{};
  m.utime = m.publish_utime = now_utime;
  m.num_features = kFeatures;
  m.features.resize(kFeatures);
  for (int i = 0; i < kFeatures; ++i) {
    image_feature_t& f = m.features[static_cast<std::size_t>(i)];
    f.label = i + 1;
    f.u = 100.0 + 50.0 * i;
    f.v = 200.0;
    f.found = true;
    f.window_half_width = f.window_half_height = 20.0;
    f.std_u = f.std_v = 0.5;
  }
  return m;
}

target_pose_t Pose(int64_t now_utime) {
  target_pose_t m{};
  m.utime = m.publish_utime = now_utime;
  m.status = target_pose_t::STATUS_TRACKING;
  m.model_version = 1;
  m.p_EO[2] = 0.2;
  for (double& s : m.std) s = 1e-3;
  m.num_features_used = kFeatures;
  return m;
}

target_model_t Model(int64_t now_utime) {
  target_model_t m{};
  m.utime = m.publish_utime = now_utime;
  m.num_features = kFeatures;
  m.labels = {1, 2, 3, 4, 5};
  m.points_O = {{0, 0, 0}, {0.05, 0, 0}, {0.05, 0.04, 0}, {0, 0.04, 0.01}, {0.02, 0.02, 0.02}};
  m.std_O.assign(kFeatures, std::vector<double>(3, 1e-3));
  m.model_version = 1;
  m.converged_std = 5e-4;
  m.origin_label = 1;
  m.axis_label = 2;
  m.plane_label = 3;
  return m;
}

servo_status_t Servo(int64_t now_utime) {
  servo_status_t m{};
  m.utime = m.publish_utime = now_utime;
  m.message = "fuzz";
  return m;
}

sim_robot_truth_t RobotTruth(int64_t now_utime) {
  sim_robot_truth_t m{};
  m.utime = now_utime;
  m.num_joints = kJoints;
  m.position.assign(kJoints, 0.1);
  return m;
}

sim_truth_t Truth(int64_t now_utime) {
  sim_truth_t m{};
  m.utime = now_utime;
  m.num_features = kFeatures;
  m.labels = {1, 2, 3, 4, 5};
  m.points_O.assign(kFeatures, std::vector<double>(3, 0.01));
  m.u.assign(kFeatures, 100.0);
  m.v.assign(kFeatures, 100.0);
  m.visible.assign(kFeatures, 1);
  return m;
}

process_health_t Health(int64_t now_utime) {
  process_health_t m{};
  m.utime = now_utime;
  m.process = "pbvs_fuzz";
  m.note = "fuzzing";
  m.num_inputs = 1;
  m.inputs.resize(1);
  m.inputs[0].channel = kRobotStatusChannel;
  return m;
}

void WriteBigEndian(std::vector<uint8_t>* bytes, std::size_t offset, uint64_t value,
                    std::size_t width) {
  for (std::size_t i = 0; i < width; ++i) {
    (*bytes)[offset + i] = static_cast<uint8_t>(value >> (8 * (width - 1 - i)));
  }
}

}  // namespace

const char* ToString(FuzzKind kind) {
  switch (kind) {
    case FuzzKind::kRandomBytes: return "random_bytes";
    case FuzzKind::kWrongType: return "wrong_type";
    case FuzzKind::kTruncated: return "truncated";
    case FuzzKind::kTrailing: return "trailing";
    case FuzzKind::kHugeCount: return "huge_count";
    case FuzzKind::kNegativeCount: return "negative_count";
    case FuzzKind::kBadString: return "bad_string";
    case FuzzKind::kNonFinite: return "non_finite";
    case FuzzKind::kAbsurdStamp: return "absurd_stamp";
    case FuzzKind::kBitFlips: return "bit_flips";
  }
  return "?";
}

const std::vector<std::string>& FuzzableChannels() {
  static const std::vector<std::string> channels = {
      kRobotCommandChannel, kRobotStatusChannel,   kSimRobotTruthChannel,
      kCameraImageChannel,  kImageFeaturesChannel, kFeaturePredictionChannel,
      kTargetPoseChannel,   kTargetModelChannel,   kServoStatusChannel,
      kSimTruthChannel,     kHealthChannel};
  return channels;
}

WireTemplate MakeWireTemplate(const std::string& channel, int64_t now_utime,
                              MessageSigner* signer) {
  if (channel == kRobotCommandChannel) return Made(channel, Command(now_utime), signer);
  if (channel == kRobotStatusChannel) return Made(channel, Status(now_utime), signer);
  if (channel == kSimRobotTruthChannel) return Made(channel, RobotTruth(now_utime), signer);
  if (channel == kCameraImageChannel) return Made(channel, Image(now_utime), signer);
  if (channel == kImageFeaturesChannel || channel == kFeaturePredictionChannel) {
    return Made(channel, Features(now_utime), signer);
  }
  if (channel == kTargetPoseChannel) return Made(channel, Pose(now_utime), signer);
  if (channel == kTargetModelChannel) return Made(channel, Model(now_utime), signer);
  if (channel == kServoStatusChannel) return Made(channel, Servo(now_utime), signer);
  if (channel == kSimTruthChannel) return Made(channel, Truth(now_utime), signer);
  if (channel == kHealthChannel) return Made(channel, Health(now_utime), signer);
  std::string known;
  for (const std::string& c : FuzzableChannels()) known += (known.empty() ? "" : ", ") + c;
  throw std::invalid_argument("fuzz channel: expected one of " + known + ", received '" +
                              channel + "'");
}

MessageFuzzer::MessageFuzzer(uint64_t seed, std::optional<BusKey> key)
    : random_(seed), key_(std::move(key)) {}

std::size_t MessageFuzzer::Uniform(std::size_t n) {
  return static_cast<std::size_t>(random_() % n);
}

const WireField* MessageFuzzer::Pick(const WireTemplate& valid, WireField::Kind kind) {
  std::vector<const WireField*> fields;
  for (const WireField& f : valid.layout) {
    // The auth trailer's source string is the receiver's business too, but aiming at the
    // payload's fields is what finds decoder bugs; the trailer is reached by kBitFlips.
    if (f.kind == kind) fields.push_back(&f);
  }
  return fields.empty() ? nullptr : fields[Uniform(fields.size())];
}

void MessageFuzzer::Seal(const std::string& channel, FuzzedMessage* message) const {
  if (!key_ || message->bytes.size() < kAuthMacBytes) return;
  const MessageMac mac = ComputeMessageMac(*key_, channel, message->bytes.data(),
                                           message->bytes.size());
  std::copy(mac.begin(), mac.end(),
            message->bytes.end() - static_cast<std::ptrdiff_t>(kAuthMacBytes));
  message->sealed = true;
}

FuzzedMessage MessageFuzzer::Next(const WireTemplate& valid) {
  return Make(static_cast<FuzzKind>(Uniform(kNumFuzzKinds)), valid);
}

FuzzedMessage MessageFuzzer::Make(FuzzKind kind, const WireTemplate& valid) {
  FuzzedMessage out;
  out.kind = kind;
  out.bytes = valid.bytes;
  std::ostringstream what;
  const std::size_t size = valid.bytes.size();
  switch (kind) {
    case FuzzKind::kRandomBytes: {
      const std::size_t length = Uniform(std::min<std::size_t>(2 * size, 4096) + 1);
      out.bytes.resize(length);
      for (std::size_t i = 0; i < length; ++i) out.bytes[i] = static_cast<uint8_t>(random_());
      const bool keep_type = length >= 8 && Uniform(2) == 0;
      if (keep_type) std::memcpy(out.bytes.data(), valid.bytes.data(), 8);
      what << length << " random bytes" << (keep_type ? " behind the right fingerprint" : "");
      break;
    }
    case FuzzKind::kWrongType: {
      // Another project type's fingerprint: a valid message of one type must never decode
      // as another.
      const uint64_t other = Uniform(2) == 0 ? static_cast<uint64_t>(image_t::getHash())
                                             : static_cast<uint64_t>(robot_command_t::getHash());
      uint64_t own = 0;
      for (int i = 0; i < 8; ++i) own = (own << 8) | valid.bytes[static_cast<std::size_t>(i)];
      WriteBigEndian(&out.bytes, 0, own == other ? other ^ 1u : other, 8);
      what << "another type's fingerprint";
      break;
    }
    case FuzzKind::kTruncated: {
      const std::size_t length = Uniform(size);
      out.bytes.resize(length);
      what << "cut at " << length << " of " << size << " bytes";
      break;
    }
    case FuzzKind::kTrailing: {
      const std::size_t extra = 1 + Uniform(16);
      for (std::size_t i = 0; i < extra; ++i) out.bytes.push_back(static_cast<uint8_t>(random_()));
      what << extra << " trailing bytes";
      break;
    }
    case FuzzKind::kHugeCount:
    case FuzzKind::kNegativeCount: {
      const WireField* field = Pick(valid, WireField::kCount);
      if (field == nullptr) return Make(FuzzKind::kTruncated, valid);
      static const int32_t huge[] = {1 << 28, std::numeric_limits<int32_t>::max(), 257, 8193,
                                     1 << 20};
      static const int32_t negative[] = {-1, -(1 << 28), std::numeric_limits<int32_t>::min()};
      const int32_t value = kind == FuzzKind::kHugeCount ? huge[Uniform(5)] : negative[Uniform(3)];
      WriteBigEndian(&out.bytes, field->offset, static_cast<uint32_t>(value), 4);
      what << field->name << " = " << value;
      if (Uniform(2) == 0) {  // the payload cut short after the count, as in the crash case
        out.bytes.resize(field->offset + 4 + Uniform(size - field->offset - 4 + 1));
        what << ", cut at " << out.bytes.size() << " bytes";
      }
      break;
    }
    case FuzzKind::kBadString: {
      const WireField* field = Pick(valid, WireField::kStringLength);
      if (field == nullptr) return Make(FuzzKind::kTruncated, valid);
      static const int32_t lengths[] = {0, -1, std::numeric_limits<int32_t>::max(), 1 << 28,
                                        5000};
      const int32_t value = lengths[Uniform(5)];
      WriteBigEndian(&out.bytes, field->offset, static_cast<uint32_t>(value), 4);
      what << field->name << " length " << value;
      break;
    }
    case FuzzKind::kNonFinite: {
      const WireField* field = Pick(valid, WireField::kDoubles);
      if (field == nullptr) return Make(FuzzKind::kTruncated, valid);
      static const double values[] = {std::numeric_limits<double>::quiet_NaN(),
                                      std::numeric_limits<double>::infinity(),
                                      -std::numeric_limits<double>::infinity()};
      const double value = values[Uniform(3)];
      const std::size_t index = Uniform(field->count);
      uint64_t bits = 0;
      std::memcpy(&bits, &value, sizeof bits);
      WriteBigEndian(&out.bytes, field->offset + 8 * index, bits, 8);
      what << field->name << "[" << index << "] = " << value;
      Seal(valid.channel, &out);
      break;
    }
    case FuzzKind::kAbsurdStamp: {
      const int64_t now = [&] {
        const WireField* first = Pick(valid, WireField::kStamp);
        if (first == nullptr) return int64_t{0};
        uint64_t v = 0;
        for (int i = 0; i < 8; ++i) v = (v << 8) | valid.bytes[first->offset + static_cast<std::size_t>(i)];
        return static_cast<int64_t>(v);
      }();
      static const char* names[] = {"+1 h", "-1 h", "INT64_MAX", "INT64_MIN", "0"};
      const std::size_t choice = Uniform(5);
      const int64_t stamps[] = {now + kHourUtime, now - kHourUtime,
                                std::numeric_limits<int64_t>::max(),
                                std::numeric_limits<int64_t>::min(), 0};
      int fields = 0;
      for (const WireField& f : valid.layout) {  // every stamp: none stays plausible
        if (f.kind != WireField::kStamp) continue;
        WriteBigEndian(&out.bytes, f.offset, static_cast<uint64_t>(stamps[choice]), 8);
        ++fields;
      }
      if (fields == 0) return Make(FuzzKind::kTruncated, valid);
      what << fields << " stamps " << names[choice];
      Seal(valid.channel, &out);
      break;
    }
    case FuzzKind::kBitFlips: {
      const std::size_t flips = 1 + Uniform(8);
      for (std::size_t i = 0; i < flips; ++i) {
        out.bytes[Uniform(size)] ^= static_cast<uint8_t>(1u << Uniform(8));
      }
      what << flips << " bits flipped";
      break;
    }
  }
  out.what = what.str();
  return out;
}

}  // namespace pbvs
