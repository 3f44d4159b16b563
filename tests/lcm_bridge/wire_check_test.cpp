#include "lcm_bridge/wire_check.h"

#include <cstdint>
#include <algorithm>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lcm_bridge/lcm_codec.h"
#include "lcm_bridge/lcm_test_helpers.h"
#include "pbvs/image_feature_t.hpp"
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
#include "test_support/allocation_guard.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::AllocationGuard;

// Every hostile buffer below is checked under this cap: the largest honest allocation of these
// small messages is a few hundred bytes, a decoder trusting a patched count asks for GBs.
constexpr std::size_t kAllocationCap = std::size_t{1} << 20;

// ---------------------------------------------------------------------------------------------
// The layouts of lcm_types/*.lcm, written here from the .lcm files (not from wire_check.cpp)
// and checked against the generated encoder: the offsets of every count and string length.

// A count field (array size or image dimension) at `offset`, checked against limits.*limit.
struct CountField {
  std::string name;  // as CheckWire names it, e.g. "num_joints"
  std::size_t offset = 0;
  int32_t value = 0;  // in the well-formed message
  int WireLimits::*limit = nullptr;
  std::string limit_words;  // how CheckWire names the limit, e.g. "at most 16 joints"
  // Which field refuses the message when the limit is narrowed to value - 1 (image_t.size is
  // caught by row_stride's bound max_image_bytes / height first).
  std::string narrowed_refusal;
};

// A string field whose int32 length (including the zero) is at `offset`.
struct StringField {
  std::string name;
  std::size_t offset = 0;
  std::string value;
};

class Layout {
 public:
  void Skip(std::size_t bytes) { pos_ += bytes; }
  void Count(const std::string& name, int32_t value, int WireLimits::*limit,
             const std::string& limit_words, std::size_t element_bytes,
             const std::string& narrowed_refusal = "") {
    counts_.push_back({name, pos_, value, limit, limit_words,
                       narrowed_refusal.empty() ? name : narrowed_refusal});
    pos_ += 4 + static_cast<std::size_t>(value) * element_bytes;
  }
  // A count whose elements are not right after it (image_t.width, height).
  void Dimension(const std::string& name, int32_t value, int WireLimits::*limit,
                 const std::string& limit_words) {
    Count(name, value, limit, limit_words, 0);
  }
  void String(const std::string& name, const std::string& value) {
    strings_.push_back({name, pos_, value});
    pos_ += 4 + value.size() + 1;
  }
  // auth_t: source, stream_id, sequence, mac[32].
  void Auth(const auth_t& auth) {
    String("auth.source", auth.source);
    Skip(8 + 8 + 32);
  }
  std::size_t size() const { return pos_; }
  const std::vector<CountField>& counts() const { return counts_; }
  const std::vector<StringField>& strings() const { return strings_; }

 private:
  std::size_t pos_ = 8;  // the fingerprint
  std::vector<CountField> counts_;
  std::vector<StringField> strings_;
};

constexpr std::size_t kFeatureBytes = 4 + 8 + 8 + 1 + 4 * 8;  // image_feature_t, no fingerprint

std::string Joints(int n) { return "at most " + std::to_string(n) + " joints"; }
std::string Features(int n) { return "at most " + std::to_string(n) + " features"; }

void FillAuth(auth_t* auth) {
  auth->source = "test source pid 42";
  auth->stream_id = 0x0123456789abcdefLL;
  auth->sequence = 7;
  for (int i = 0; i < 32; ++i) auth->mac[i] = static_cast<uint8_t>(3 * i + 1);
}

template <typename Message>
struct Wire;

template <>
struct Wire<robot_command_t> {
  static robot_command_t Make() {
    robot_command_t m{};
    m.utime = 1000;
    m.source_utime = 990;
    m.num_joints = 3;
    m.position = {0.1, -0.2, 0.3};
    m.velocity = {0.0, 0.5, -0.5};
    FillAuth(&m.auth);
    return m;
  }
  static Layout Describe(const robot_command_t& m, const WireLimits& l) {
    Layout layout;
    layout.Skip(8 + 8);
    layout.Count("num_joints", m.num_joints, &WireLimits::max_joints, Joints(l.max_joints), 2 * 8);
    layout.Auth(m.auth);
    return layout;
  }
};

template <>
struct Wire<robot_status_t> {
  static robot_status_t Make() {
    robot_status_t m{};
    m.utime = 2000;
    m.num_joints = 3;
    m.position = {0.1, 0.2, 0.3};
    m.velocity = {0.01, 0.02, 0.03};
    m.commanded_position = {0.11, 0.21, 0.31};
    m.mode = robot_status_t::MODE_TRACKING;
    m.fault_flags = robot_status_t::FAULT_JOINT_LIMIT_CLAMPED;
    m.commands_received = 10;
    m.commands_rejected = 1;
    m.commands_clamped = 2;
    m.commands_stale = 3;
    m.last_command_utime = 1900;
    m.commands_unauthenticated = 4;
    m.commands_foreign = 5;
    m.command_source = "pbvs_controller pid 7";
    m.last_refusal = "ROBOT_COMMAND: a refusal";
    FillAuth(&m.auth);
    return m;
  }
  static Layout Describe(const robot_status_t& m, const WireLimits& l) {
    Layout layout;
    layout.Skip(8);
    layout.Count("num_joints", m.num_joints, &WireLimits::max_joints, Joints(l.max_joints), 3 * 8);
    layout.Skip(1 + 4 + 7 * 8);
    layout.String("command_source", m.command_source);
    layout.String("last_refusal", m.last_refusal);
    layout.Auth(m.auth);
    return layout;
  }
};

template <>
struct Wire<sim_robot_truth_t> {
  static sim_robot_truth_t Make() {
    sim_robot_truth_t m{};
    m.utime = 3000;
    m.num_joints = 2;
    m.position = {1.0, -1.0};
    FillAuth(&m.auth);
    return m;
  }
  static Layout Describe(const sim_robot_truth_t& m, const WireLimits& l) {
    Layout layout;
    layout.Skip(8);
    layout.Count("num_joints", m.num_joints, &WireLimits::max_joints, Joints(l.max_joints), 8);
    layout.Auth(m.auth);
    return layout;
  }
};

template <>
struct Wire<image_t> {
  static image_t Make() {
    image_t m{};
    m.utime = 4000;
    m.seq = 12;
    m.width = 4;
    m.height = 3;
    m.row_stride = 5;
    m.pixel_format = image_t::PIXEL_FORMAT_GRAY8;
    m.size = 15;
    for (int i = 0; i < m.size; ++i) m.data.push_back(static_cast<uint8_t>(10 * i));
    FillAuth(&m.auth);
    return m;
  }
  static Layout Describe(const image_t& m, const WireLimits&) {
    Layout layout;
    layout.Skip(8 + 8);
    layout.Dimension("width", m.width, &WireLimits::max_image_width, "the camera's width at most");
    layout.Dimension("height", m.height, &WireLimits::max_image_height,
                     "the camera's height at most");
    layout.Skip(4 + 1);  // row_stride, pixel_format
    layout.Count("size", m.size, &WireLimits::max_image_bytes, "max_image_bytes", 1, "row_stride");
    layout.Auth(m.auth);
    return layout;
  }
};

template <>
struct Wire<image_features_t> {
  static image_features_t Make() {
    image_features_t m{};
    m.utime = 5000;
    m.publish_utime = 5010;
    m.image_seq = 13;
    for (int i = 0; i < 2; ++i) {
      image_feature_t f{};
      f.label = 100 + i;
      f.u = 320.5 + i;
      f.v = 240.25 - i;
      f.found = i == 0;
      f.window_half_width = 8.0;
      f.window_half_height = 6.0;
      f.std_u = 0.5;
      f.std_v = 0.75;
      m.features.push_back(f);
    }
    m.num_features = 2;
    FillAuth(&m.auth);
    return m;
  }
  static Layout Describe(const image_features_t& m, const WireLimits& l) {
    Layout layout;
    layout.Skip(3 * 8);
    layout.Count("num_features", m.num_features, &WireLimits::max_features,
                 Features(l.max_features), kFeatureBytes);
    layout.Auth(m.auth);
    return layout;
  }
};

template <>
struct Wire<target_pose_t> {
  static target_pose_t Make() {
    target_pose_t m{};
    m.utime = 6000;
    m.publish_utime = 6010;
    m.status = target_pose_t::STATUS_TRACKING;
    m.model_version = 3;
    for (int i = 0; i < 3; ++i) {
      m.p_EO[i] = 0.1 * (i + 1);
      m.rpy_EO[i] = -0.1 * (i + 1);
    }
    for (int i = 0; i < 6; ++i) {
      m.velocity[i] = 0.01 * i;
      m.std[i] = 0.001 * (i + 1);
    }
    m.num_features_used = 5;
    FillAuth(&m.auth);
    return m;
  }
  static Layout Describe(const target_pose_t& m, const WireLimits&) {
    Layout layout;
    layout.Skip(8 + 8 + 1 + 4 + 18 * 8 + 4);
    layout.Auth(m.auth);
    return layout;
  }
};

template <>
struct Wire<target_model_t> {
  static target_model_t Make() {
    target_model_t m{};
    m.utime = 7000;
    m.publish_utime = 7010;
    m.num_features = 3;
    for (int i = 0; i < 3; ++i) {
      m.labels.push_back(i + 1);
      m.points_O.push_back({0.01 * i, 0.02 * i, 0.0});
      m.std_O.push_back({0.001, 0.002, 0.003});
    }
    m.update_count = 4;
    m.model_version = 2;
    m.converged = true;
    m.converged_std = 5e-4;
    m.skips_feature_missing = 1;
    m.skips_low_parallax = 2;
    m.skips_degenerate = 3;
    m.last_skip_reason = "low parallax";
    m.origin_label = 1;
    m.axis_label = 2;
    m.plane_label = 3;
    m.consistency_warning = "innovations too large";
    m.innovation_fit_px = 2.5;
    for (int i = 0; i < 3; ++i) {
      m.p_EC[i] = 0.01 * i;
      m.std_p_EC[i] = 1e-4;
    }
    m.hand_eye_state = target_model_t::HAND_EYE_REFINED;
    m.hand_eye_message = "trusted";
    FillAuth(&m.auth);
    return m;
  }
  static Layout Describe(const target_model_t& m, const WireLimits& l) {
    Layout layout;
    layout.Skip(8 + 8);
    layout.Count("num_features", m.num_features, &WireLimits::max_features,
                 Features(l.max_features), 4 + 3 * 8 + 3 * 8);
    layout.Skip(4 + 4 + 1 + 8 + 3 * 4);
    layout.String("last_skip_reason", m.last_skip_reason);
    layout.Skip(3 * 4);
    layout.String("consistency_warning", m.consistency_warning);
    layout.Skip(8 + 12 * 8 + 1);
    layout.String("hand_eye_message", m.hand_eye_message);
    layout.Auth(m.auth);
    return layout;
  }
};

template <>
struct Wire<servo_status_t> {
  static servo_status_t Make() {
    servo_status_t m{};
    m.utime = 8000;
    m.publish_utime = 8010;
    m.mode = servo_status_t::MODE_SERVO;
    for (int i = 0; i < 3; ++i) {
      m.error_translation[i] = 0.01 * i;
      m.error_theta_u[i] = 0.02 * i;
      m.desired_p_EO[i] = 0.1 * i;
      m.desired_rpy_EO[i] = 0.2 * i;
      m.released_theta_u[i] = 0.001 * i;
    }
    m.error_translation_norm = 0.5;
    m.error_rotation_norm = 0.25;
    m.reason = servo_status_t::REASON_NONE;
    m.message = "servoing";
    FillAuth(&m.auth);
    return m;
  }
  static Layout Describe(const servo_status_t& m, const WireLimits&) {
    Layout layout;
    layout.Skip(8 + 8 + 1 + 17 * 8 + 1);
    layout.String("message", m.message);
    layout.Auth(m.auth);
    return layout;
  }
};

template <>
struct Wire<sim_truth_t> {
  static sim_truth_t Make() {
    sim_truth_t m{};
    m.utime = 9000;
    m.image_seq = 14;
    for (int i = 0; i < 3; ++i) {
      m.p_EO[i] = 0.1 * i;
      m.rpy_EO[i] = 0.2 * i;
      m.p_BC[i] = 0.3 * i;
      m.rpy_BC[i] = 0.4 * i;
    }
    m.num_features = 2;
    m.labels = {5, 6};
    m.points_O = {{0.0, 0.0, 0.0}, {0.05, 0.0, 0.0}};
    m.u = {100.0, 200.0};
    m.v = {150.0, 250.0};
    m.visible = {true, false};
    FillAuth(&m.auth);
    return m;
  }
  static Layout Describe(const sim_truth_t& m, const WireLimits& l) {
    Layout layout;
    layout.Skip(8 + 8 + 12 * 8);
    layout.Count("num_features", m.num_features, &WireLimits::max_features,
                 Features(l.max_features), 4 + 3 * 8 + 8 + 8 + 1);
    layout.Auth(m.auth);
    return layout;
  }
};

template <>
struct Wire<process_health_t> {
  static process_health_t Make() {
    process_health_t m{};
    m.utime = 10000;
    m.process = "pbvs_estimator";
    m.pid = 1234;
    m.uptime = 12.5;
    m.note = "waiting for ROBOT_STATUS";
    for (int i = 0; i < 2; ++i) {
      bus_input_t input{};
      input.channel = i == 0 ? "ROBOT_STATUS" : "IMAGE_FEATURES";
      input.accepted = 100 + i;
      input.malformed = 1;
      input.unauthenticated = 2;
      input.replayed = 3;
      input.foreign = 4;
      input.out_of_window = 5;
      input.invalid = 6;
      input.last_accepted_utime = 9999;
      input.stream_source = "publisher " + std::to_string(i);
      input.last_refusal = i == 0 ? "" : "IMAGE_FEATURES: some reason";
      m.inputs.push_back(input);
    }
    m.num_inputs = 2;
    FillAuth(&m.auth);
    return m;
  }
  static Layout Describe(const process_health_t& m, const WireLimits&) {
    Layout layout;
    layout.Skip(8);
    layout.String("process", m.process);
    layout.Skip(4 + 8);
    layout.String("note", m.note);
    // The inputs are not fixed-size: the count's elements are described one by one.
    layout.Count("num_inputs", m.num_inputs, &WireLimits::max_health_inputs, "max_health_inputs",
                 0);
    for (const bus_input_t& input : m.inputs) {
      layout.String("inputs.channel", input.channel);
      layout.Skip(8 * 8);
      layout.String("inputs.stream_source", input.stream_source);
      layout.String("inputs.last_refusal", input.last_refusal);
    }
    layout.Auth(m.auth);
    return layout;
  }
};

// ---------------------------------------------------------------------------------------------
// Byte helpers.

int32_t ReadInt32(const std::vector<uint8_t>& bytes, std::size_t offset) {
  uint32_t value = 0;
  for (int i = 0; i < 4; ++i) value = (value << 8) | bytes.at(offset + i);
  return static_cast<int32_t>(value);
}

void PutInt32(std::vector<uint8_t>* bytes, std::size_t offset, int32_t value) {
  const auto u = static_cast<uint32_t>(value);
  for (int i = 0; i < 4; ++i) bytes->at(offset + i) = static_cast<uint8_t>(u >> (24 - 8 * i));
}

void PutInt64(std::vector<uint8_t>* bytes, std::size_t offset, int64_t value) {
  const auto u = static_cast<uint64_t>(value);
  for (int i = 0; i < 8; ++i) bytes->at(offset + i) = static_cast<uint8_t>(u >> (56 - 8 * i));
}

std::vector<uint8_t> WithInt32(std::vector<uint8_t> bytes, std::size_t offset, int32_t value) {
  PutInt32(&bytes, offset, value);
  return bytes;
}

// CheckWire's refusal of data[0, size), or "" (and a failure) if it accepts.
template <typename Message>
std::string RefusalOf(const std::vector<uint8_t>& bytes, const WireLimits& limits = {}) {
  try {
    CheckWire<Message>(bytes.data(), bytes.size(), limits);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "CheckWire<" << Message::getTypeName() << "> accepted " << bytes.size()
                << " bytes";
  return "";
}

// A hostile buffer: CheckWire refuses it with a message containing `part`, DecodeLcm refuses it
// too (and says CheckWire's reason), and nothing allocates more than kAllocationCap meanwhile.
// DecodeLcm runs only once CheckWire has refused, so a regression in CheckWire fails here
// rather than letting the generated decoder allocate what the buffer claims.
template <typename Message>
void ExpectRefused(const std::vector<uint8_t>& bytes, const std::string& part,
                   const WireLimits& limits = {}) {
  AllocationGuard guard(kAllocationCap);
  const std::string refusal = RefusalOf<Message>(bytes, limits);
  ASSERT_FALSE(refusal.empty());
  EXPECT_TRUE(test::Contains(refusal, Message::getTypeName()));
  EXPECT_TRUE(test::Contains(refusal, ": expected "));
  EXPECT_TRUE(test::Contains(refusal, ", received "));
  EXPECT_TRUE(test::Contains(refusal, part));
  EXPECT_REJECTED(DecodeLcm<Message>(bytes, limits), refusal);
  EXPECT_EQ(guard.refused(), 0) << "something asked for " << guard.largest() << " bytes";
}

// ---------------------------------------------------------------------------------------------
// The same checks for every project message type.

template <typename Message>
class WireCheckEveryTypeTest : public ::testing::Test {
 protected:
  static Message Make() { return Wire<Message>::Make(); }
  static std::vector<uint8_t> Bytes() { return EncodeLcm(Make()); }
  static Layout Describe(const WireLimits& limits = {}) {
    return Wire<Message>::Describe(Make(), limits);
  }
};

using MessageTypes =
    ::testing::Types<robot_command_t, robot_status_t, image_t, image_features_t, target_pose_t,
                     target_model_t, servo_status_t, sim_robot_truth_t, sim_truth_t,
                     process_health_t>;

struct TypeNames {
  template <typename T>
  static std::string GetName(int) {
    return T::getTypeName();
  }
};
TYPED_TEST_SUITE(WireCheckEveryTypeTest, MessageTypes, TypeNames);

TYPED_TEST(WireCheckEveryTypeTest, LayoutMatchesTheGeneratedEncoder) {
  const std::vector<uint8_t> bytes = this->Bytes();
  const Layout layout = this->Describe();
  ASSERT_EQ(layout.size(), bytes.size());
  for (const CountField& count : layout.counts()) {
    EXPECT_EQ(ReadInt32(bytes, count.offset), count.value) << count.name;
  }
  for (const StringField& field : layout.strings()) {
    ASSERT_EQ(ReadInt32(bytes, field.offset), static_cast<int32_t>(field.value.size() + 1))
        << field.name;
    const std::string text(bytes.begin() + field.offset + 4,
                           bytes.begin() + field.offset + 4 + field.value.size());
    EXPECT_EQ(text, field.value) << field.name;
    EXPECT_EQ(bytes[field.offset + 4 + field.value.size()], 0) << field.name;
  }
  // The MAC is the last 32 bytes.
  const TypeParam message = this->Make();
  EXPECT_EQ(std::memcmp(bytes.data() + bytes.size() - kAuthMacBytes, message.auth.mac,
                        kAuthMacBytes),
            0);
}

// CheckWire reports where it found the counts and string lengths (the fuzzer aims at them):
// the same places, in the same order, as the layout above.
TYPED_TEST(WireCheckEveryTypeTest, CheckWiresReportedLayoutMatches) {
  const std::vector<uint8_t> bytes = this->Bytes();
  const Layout expected = this->Describe();
  const std::string type = TypeParam::getTypeName();
  WireLayout reported;
  CheckWire<TypeParam>(bytes.data(), bytes.size(), WireLimits(), &reported);
  std::vector<std::pair<std::string, std::size_t>> counts, strings;
  for (const WireField& field : reported) {
    if (field.kind == WireField::kCount) counts.emplace_back(field.name, field.offset);
    if (field.kind == WireField::kStringLength) strings.emplace_back(field.name, field.offset);
    ASSERT_LE(field.offset + (field.kind == WireField::kDoubles ? 8 * field.count : 4),
              bytes.size())
        << field.name;
    if (field.name == type + ".utime") {
      ASSERT_EQ(field.kind, WireField::kStamp);
      int64_t utime = 0;
      for (int i = 0; i < 8; ++i) utime = (utime << 8) | bytes[field.offset + i];
      EXPECT_EQ(utime, this->Make().utime);
    }
  }
  std::vector<std::pair<std::string, std::size_t>> expected_counts, expected_strings;
  for (const CountField& c : expected.counts()) expected_counts.emplace_back(type + "." + c.name, c.offset);
  for (const StringField& f : expected.strings()) {
    expected_strings.emplace_back(type + "." + f.name, f.offset);
  }
  EXPECT_EQ(counts, expected_counts);
  EXPECT_EQ(strings, expected_strings);
}

TYPED_TEST(WireCheckEveryTypeTest, WellFormedMessagePassesAndDecodesIdentically) {
  const std::vector<uint8_t> bytes = this->Bytes();
  AllocationGuard guard(kAllocationCap);
  EXPECT_NO_THROW(CheckWire<TypeParam>(bytes.data(), bytes.size(), WireLimits()));
  const TypeParam decoded = DecodeLcm<TypeParam>(bytes);
  // Encoding is deterministic: equal bytes, equal messages.
  EXPECT_EQ(EncodeLcm(decoded), bytes);
  EXPECT_EQ(decoded.auth.source, "test source pid 42");
  EXPECT_EQ(decoded.auth.sequence, 7);
  EXPECT_EQ(decoded.utime, this->Make().utime);
  EXPECT_EQ(guard.refused(), 0);
}

TYPED_TEST(WireCheckEveryTypeTest, ZeroCountsAndEmptyStringsPass) {
  const TypeParam empty{};  // value-initialised: every count 0, every string ""
  const std::vector<uint8_t> bytes = EncodeLcm(empty);
  EXPECT_NO_THROW(CheckWire<TypeParam>(bytes.data(), bytes.size(), WireLimits()));
  EXPECT_EQ(EncodeLcm(DecodeLcm<TypeParam>(bytes)), bytes);
}

TYPED_TEST(WireCheckEveryTypeTest, EveryTruncationIsRefusedNamingWhatWasExpected) {
  const std::vector<uint8_t> bytes = this->Bytes();
  for (std::size_t size = 0; size < bytes.size(); ++size) {
    SCOPED_TRACE("truncated to " + std::to_string(size) + " of " + std::to_string(bytes.size()));
    // A buffer of exactly `size` bytes, so a read past its end is a read past an allocation.
    const std::vector<uint8_t> truncated(bytes.begin(), bytes.begin() + size);
    const std::string part = size < 8 ? "at least the 8-byte fingerprint" : "more bytes";
    ExpectRefused<TypeParam>(truncated, part);
    if (::testing::Test::HasFailure()) break;  // one report, not hundreds
  }
}

TYPED_TEST(WireCheckEveryTypeTest, TrailingBytesAreRefused) {
  std::vector<uint8_t> bytes = this->Bytes();
  const std::size_t size = bytes.size();
  bytes.push_back(0);
  ExpectRefused<TypeParam>(bytes, std::to_string(size) + " bytes (one whole message)");
  ExpectRefused<TypeParam>(bytes, "1 trailing bytes");
  bytes.insert(bytes.end(), 100, 0xAB);
  ExpectRefused<TypeParam>(bytes, "101 trailing bytes");
}

TYPED_TEST(WireCheckEveryTypeTest, WrongFingerprintIsRefused) {
  const std::vector<uint8_t> bytes = this->Bytes();
  const std::string type = TypeParam::getTypeName();
  for (std::size_t i = 0; i < 8; ++i) {
    SCOPED_TRACE("fingerprint byte " + std::to_string(i));
    std::vector<uint8_t> patched = bytes;
    patched[i] ^= 0x01;
    ExpectRefused<TypeParam>(patched, type + ": expected the fingerprint of " + type);
  }
  std::vector<uint8_t> zero = bytes;
  PutInt64(&zero, 0, 0);
  ExpectRefused<TypeParam>(zero, "another type's (0x0000000000000000)");
}

// Each count patched in the encoded bytes to a hostile value: refused at the count, naming its
// limit, before anything is allocated (2^28 doubles are 2 GB; 2^31 - 1 of a 53-byte feature
// overflows the int the generated decoder sizes with).
TYPED_TEST(WireCheckEveryTypeTest, HostileCountsAreRefusedWithoutAllocating) {
  const std::vector<uint8_t> bytes = this->Bytes();
  const WireLimits limits;
  const Layout layout = this->Describe(limits);
  for (const CountField& count : layout.counts()) {
    const int32_t limit = limits.*count.limit;
    for (const int32_t value : {int32_t{-1}, std::numeric_limits<int32_t>::min(),
                                int32_t{1} << 28, std::numeric_limits<int32_t>::max(),
                                limit + 1}) {
      SCOPED_TRACE(count.name + " = " + std::to_string(value));
      const std::string field = std::string(TypeParam::getTypeName()) + "." + count.name;
      ExpectRefused<TypeParam>(WithInt32(bytes, count.offset, value),
                               field + ": expected 0.." + std::to_string(limit) + " (" +
                                   count.limit_words + "), received " + std::to_string(value));
    }
  }
}

// A count within the limits but beyond the bytes that follow is refused as well, still without
// allocating what the count claims.
TYPED_TEST(WireCheckEveryTypeTest, CountsBeyondTheBytesPresentAreRefusedWithoutAllocating) {
  const std::vector<uint8_t> bytes = this->Bytes();
  const WireLimits limits;
  const Layout layout = this->Describe(limits);
  for (const CountField& count : layout.counts()) {
    SCOPED_TRACE(count.name);
    ExpectRefused<TypeParam>(WithInt32(bytes, count.offset, limits.*count.limit), "");
  }
}

// The receiver's own limits (a 6-joint arm, its camera): one more than allowed is refused and
// the message names the limit; exactly the limit passes.
TYPED_TEST(WireCheckEveryTypeTest, CountsAboveNarrowedLimitsAreRefusedNamingTheLimit) {
  const std::vector<uint8_t> bytes = this->Bytes();
  const Layout layout = this->Describe();
  for (const CountField& count : layout.counts()) {
    SCOPED_TRACE(count.name);
    ASSERT_GE(count.value, 1);
    WireLimits exact;
    exact.*count.limit = count.value;
    EXPECT_NO_THROW(CheckWire<TypeParam>(bytes.data(), bytes.size(), exact));
    WireLimits narrow;
    narrow.*count.limit = count.value - 1;
    if (narrow.*count.limit < 1) continue;  // 0 is not a valid limit
    const std::string field = std::string(TypeParam::getTypeName()) + "." + count.narrowed_refusal;
    std::string part = field + ": expected ";
    if (count.narrowed_refusal == count.name) {
      // The limit's words under the narrowed limits, e.g. "at most 2 joints".
      const Layout narrowed = Wire<TypeParam>::Describe(this->Make(), narrow);
      for (const CountField& c : narrowed.counts()) {
        if (c.name == count.name) {
          part += "0.." + std::to_string(count.value - 1) + " (" + c.limit_words + ")";
        }
      }
    }
    ExpectRefused<TypeParam>(bytes, part, narrow);
  }
}

TYPED_TEST(WireCheckEveryTypeTest, HostileStringLengthsAreRefused) {
  const std::vector<uint8_t> bytes = this->Bytes();
  const WireLimits limits;
  const std::string limit_text = "a string length of 1.." +
                                 std::to_string(limits.max_string_bytes + 1) +
                                 " bytes including its zero";
  const Layout layout = this->Describe(limits);
  ASSERT_FALSE(layout.strings().empty());  // every type has at least auth.source
  for (const StringField& string : layout.strings()) {
    const std::string field = std::string(TypeParam::getTypeName()) + "." + string.name;
    for (const int32_t length :
         {int32_t{-1}, int32_t{0}, std::numeric_limits<int32_t>::min(), int32_t{1} << 28,
          std::numeric_limits<int32_t>::max(), limits.max_string_bytes + 2}) {
      SCOPED_TRACE(string.name + " length " + std::to_string(length));
      ExpectRefused<TypeParam>(WithInt32(bytes, string.offset, length),
                               field + ": expected " + limit_text + ", received " +
                                   std::to_string(length));
    }
    // Within the limit but beyond the buffer.
    SCOPED_TRACE(string.name + " longer than the buffer");
    ExpectRefused<TypeParam>(WithInt32(bytes, string.offset, limits.max_string_bytes + 1),
                             field + ": expected " +
                                 std::to_string(limits.max_string_bytes + 1) + " more bytes");
    // The terminating zero replaced.
    std::vector<uint8_t> unterminated = bytes;
    unterminated.at(string.offset + 4 + string.value.size()) = 'x';
    ExpectRefused<TypeParam>(unterminated,
                             field + ": expected a zero-terminated string, received no "
                                     "terminating zero");
  }
}

TYPED_TEST(WireCheckEveryTypeTest, StringsAboveNarrowedLimitAreRefusedNamingTheLimit) {
  const std::vector<uint8_t> bytes = this->Bytes();
  std::size_t longest = 0;
  const Layout layout = this->Describe();
  for (const StringField& string : layout.strings()) {
    longest = std::max(longest, string.value.size());
  }
  ASSERT_GE(longest, 2u);
  WireLimits exact;
  exact.max_string_bytes = static_cast<int>(longest);
  EXPECT_NO_THROW(CheckWire<TypeParam>(bytes.data(), bytes.size(), exact));
  WireLimits narrow;
  narrow.max_string_bytes = static_cast<int>(longest) - 1;
  ExpectRefused<TypeParam>(bytes,
                           ": expected a string length of 1.." + std::to_string(longest) +
                               " bytes including its zero, received " +
                               std::to_string(longest + 1),
                           narrow);
}

// ---------------------------------------------------------------------------------------------
// Type-specific checks.

// Every type's bytes are refused as every other type by the fingerprint.
template <typename Checked, typename... Encoded>
void ExpectForeignBytesRefused() {
  (
      [] {
        if constexpr (!std::is_same_v<Checked, Encoded>) {
          SCOPED_TRACE(std::string(Encoded::getTypeName()) + " checked as " +
                       Checked::getTypeName());
          ExpectRefused<Checked>(EncodeLcm(Wire<Encoded>::Make()),
                                 std::string(Checked::getTypeName()) +
                                     ": expected the fingerprint of " + Checked::getTypeName());
        }
      }(),
      ...);
}

template <typename... Checked>
void ExpectAllForeignBytesRefused() {
  (ExpectForeignBytesRefused<Checked, robot_command_t, robot_status_t, image_t, image_features_t,
                             target_pose_t, target_model_t, servo_status_t, sim_robot_truth_t,
                             sim_truth_t, process_health_t>(),
   ...);
}

TEST(WireCheckTest, AnotherTypesBytesAreRefusedByTheFingerprint) {
  ExpectAllForeignBytesRefused<robot_command_t, robot_status_t, image_t, image_features_t,
                               target_pose_t, target_model_t, servo_status_t, sim_robot_truth_t,
                               sim_truth_t, process_health_t, image_feature_t>();
}

TEST(WireCheckTest, NullPointerAndEmptyBuffersAreRefused) {
  AllocationGuard guard(kAllocationCap);
  EXPECT_REJECTED(CheckWire<robot_command_t>(nullptr, 16, WireLimits()),
                  "robot_command_t: expected a buffer, received a null pointer");
  EXPECT_REJECTED(CheckWire<robot_command_t>(nullptr, 0, WireLimits()),
                  "expected at least the 8-byte fingerprint, received 0 bytes");
  EXPECT_REJECTED(DecodeLcm<robot_command_t>(nullptr, 0), "DecodeLcm<robot_command_t>");
}

TEST(WireCheckTest, DecodeRefusesBuffersOfTwoGigabytesOrMoreBeforeReadingThem) {
  const std::vector<uint8_t> bytes = EncodeLcm(Wire<robot_command_t>::Make());
  // The size is checked before a byte is read, so the (short) buffer is never read past.
  EXPECT_REJECTED(DecodeLcm<robot_command_t>(
                      bytes.data(), static_cast<std::size_t>(std::numeric_limits<int32_t>::max()) + 1),
                  "expected at most 2^31 - 1 bytes, received 2147483648");
}

TEST(WireCheckTest, DecodeNamesTheTypeAndCheckWiresReason) {
  std::vector<uint8_t> bytes = EncodeLcm(Wire<robot_command_t>::Make());
  PutInt32(&bytes, 24, -1);
  EXPECT_REJECTED(DecodeLcm<robot_command_t>(bytes),
                  "DecodeLcm<robot_command_t>: robot_command_t.num_joints: expected 0..16 (at "
                  "most 16 joints), received -1");
}

// image_t: the size must be row_stride x height, row_stride at least the width and at most
// max_image_bytes / height, so no product of the three can overflow or exceed the limit.
constexpr std::size_t kRowStride = 32;
constexpr std::size_t kImageSize = 37;

TEST(WireCheckTest, ImageRowStrideAndSizeMustAgree) {
  const std::vector<uint8_t> bytes = EncodeLcm(Wire<image_t>::Make());  // 4 x 3, stride 5
  ASSERT_EQ(ReadInt32(bytes, kRowStride), 5);
  ASSERT_EQ(ReadInt32(bytes, kImageSize), 15);
  ExpectRefused<image_t>(WithInt32(bytes, kRowStride, 3),
                         "image_t.row_stride: expected width (4) to max_image_bytes / height, "
                         "received 3");
  ExpectRefused<image_t>(WithInt32(bytes, kRowStride, -1), "image_t.row_stride");
  ExpectRefused<image_t>(WithInt32(bytes, kRowStride, std::numeric_limits<int32_t>::max()),
                         "image_t.row_stride");
  // row_stride x height would overflow an int32: refused by the bound, not wrapped.
  ExpectRefused<image_t>(WithInt32(bytes, kRowStride, 1 << 30), "image_t.row_stride");
  ExpectRefused<image_t>(WithInt32(bytes, kRowStride, 6),
                         "image_t.size: expected row_stride x height = 18, received 15");
  ExpectRefused<image_t>(WithInt32(bytes, kImageSize, 16),
                         "image_t.size: expected row_stride x height = 15, received 16");
}

TEST(WireCheckTest, ImageHeaderClaimingTheLargestImageOnASmallBufferDoesNotAllocateIt) {
  std::vector<uint8_t> bytes = EncodeLcm(Wire<image_t>::Make());
  const WireLimits limits;
  // 8192 x 8192, stride 8192, size 2^26: consistent and within every limit, but the buffer
  // holds 15 pixel bytes.
  PutInt32(&bytes, 24, limits.max_image_width);
  PutInt32(&bytes, 28, limits.max_image_height);
  PutInt32(&bytes, kRowStride, limits.max_image_width);
  PutInt32(&bytes, kImageSize, limits.max_image_bytes);
  ExpectRefused<image_t>(bytes, "image_t.data: expected 67108864 more bytes");
}

TEST(WireCheckTest, ImageFeatureOnItsOwnIsChecked) {
  image_feature_t feature{};
  feature.label = 3;
  feature.u = 1.5;
  const std::vector<uint8_t> bytes = EncodeLcm(feature);
  ASSERT_EQ(bytes.size(), 8 + kFeatureBytes);
  EXPECT_NO_THROW(CheckWire<image_feature_t>(bytes.data(), bytes.size(), WireLimits()));
  EXPECT_EQ(EncodeLcm(DecodeLcm<image_feature_t>(bytes)), bytes);
  for (std::size_t size = 0; size < bytes.size(); ++size) {
    ExpectRefused<image_feature_t>(std::vector<uint8_t>(bytes.begin(), bytes.begin() + size), "");
  }
  std::vector<uint8_t> trailing = bytes;
  trailing.push_back(0);
  ExpectRefused<image_feature_t>(trailing, "trailing bytes");
}

// process_health_t: real inputs, one more than max_health_inputs.
TEST(WireCheckTest, HealthWithMoreInputsThanTheLimitIsRefused) {
  process_health_t message = Wire<process_health_t>::Make();
  const WireLimits limits;
  message.inputs.resize(static_cast<std::size_t>(limits.max_health_inputs), message.inputs[0]);
  message.num_inputs = limits.max_health_inputs;
  EXPECT_NO_THROW(DecodeLcm<process_health_t>(EncodeLcm(message)));
  message.inputs.push_back(message.inputs[0]);
  message.num_inputs += 1;
  ExpectRefused<process_health_t>(
      EncodeLcm(message),
      "process_health_t.num_inputs: expected 0..64 (max_health_inputs), received 65");
}

TEST(WireCheckTest, LimitsValidateRejectsLimitsThatAreNotPositive) {
  EXPECT_NO_THROW(WireLimits().Validate());
  const std::pair<const char*, int WireLimits::*> fields[] = {
      {"max_joints", &WireLimits::max_joints},
      {"max_features", &WireLimits::max_features},
      {"max_image_width", &WireLimits::max_image_width},
      {"max_image_height", &WireLimits::max_image_height},
      {"max_image_bytes", &WireLimits::max_image_bytes},
      {"max_string_bytes", &WireLimits::max_string_bytes},
      {"max_health_inputs", &WireLimits::max_health_inputs},
  };
  for (const auto& [name, field] : fields) {
    for (const int value : {0, -1, std::numeric_limits<int>::min()}) {
      WireLimits limits;
      limits.*field = value;
      EXPECT_REJECTED(limits.Validate(), std::string("WireLimits.") + name +
                                             ": expected > 0, received " + std::to_string(value));
    }
    WireLimits one;
    one.*field = 1;
    EXPECT_NO_THROW(one.Validate()) << name;
  }
}

}  // namespace
}  // namespace pbvs
