#include "lcm_bridge/wire_check.h"

#include <stdexcept>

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

namespace pbvs {
namespace {

constexpr std::size_t kInt8 = 1;
constexpr std::size_t kInt32 = 4;
constexpr std::size_t kInt64 = 8;
constexpr std::size_t kDouble = 8;
// image_feature_t: label, u, v, found, window half width / height, std u / v.
constexpr std::size_t kImageFeatureBytes = kInt32 + 2 * kDouble + kInt8 + 4 * kDouble;

[[noreturn]] void Refuse(const std::string& where, const std::string& expected,
                         const std::string& received) {
  throw std::invalid_argument(where + ": expected " + expected + ", received " + received);
}

// Reads a big-endian encoded message front to back, refusing any field the buffer does not
// hold in full and any count outside its limit, before the caller allocates anything.
class WireCursor {
 public:
  WireCursor(const void* data, std::size_t size, const char* type, WireLayout* layout)
      : data_(static_cast<const uint8_t*>(data)), size_(size), type_(type), layout_(layout) {
    if (data_ == nullptr && size_ != 0) Refuse(type_, "a buffer", "a null pointer");
  }

  void Fingerprint(int64_t expected) {
    if (size_ < kInt64) {
      Refuse(type_, "at least the 8-byte fingerprint", std::to_string(size_) + " bytes");
    }
    const uint64_t hash = ReadUnsigned(kInt64);
    if (static_cast<int64_t>(hash) != expected) {
      Refuse(type_, "the fingerprint of " + type_, "another type's (" + Hex(hash) + ")");
    }
  }

  void Skip(const char* field, std::size_t bytes) { Need(field, bytes); pos_ += bytes; }
  // The buffer holds `bytes` more (an array about to be walked element by element).
  void Expect(const char* field, std::size_t bytes) const { Need(field, bytes); }

  // An int64 time stamp (us).
  void Stamp(const char* field) {
    Need(field, kInt64);
    Record(WireField::kStamp, field, 1);
    pos_ += kInt64;
  }

  // count doubles.
  void Doubles(const char* field, int64_t count) {
    Need(field, static_cast<std::size_t>(count) * kDouble);
    if (count > 0) Record(WireField::kDoubles, field, static_cast<std::size_t>(count));
    pos_ += static_cast<std::size_t>(count) * kDouble;
  }

  int32_t Int32(const char* field) {
    Need(field, kInt32);
    return static_cast<int32_t>(static_cast<uint32_t>(ReadUnsigned(kInt32)));
  }

  // A count field: read, then 0 <= count <= max (`what` names the limit).
  int32_t Count(const char* field, int32_t max, const std::string& what) {
    if (size_ - pos_ >= kInt32) Record(WireField::kCount, field, 1);
    const int32_t count = Int32(field);
    if (count < 0 || count > max) {
      Refuse(Name(field), "0.." + std::to_string(max) + " (" + what + ")", std::to_string(count));
    }
    return count;
  }

  // count elements of element_bytes each; count <= 2^31 and element_bytes small, so the
  // product cannot overflow a 64-bit size_t.
  void Array(const char* field, int64_t count, std::size_t element_bytes) {
    Skip(field, static_cast<std::size_t>(count) * element_bytes);
  }

  void String(const char* field, int max_bytes) {
    if (size_ - pos_ >= kInt32) Record(WireField::kStringLength, field, 1);
    const int32_t length = Int32(field);  // includes the terminating zero
    if (length < 1 || length - 1 > max_bytes) {
      Refuse(Name(field), "a string length of 1.." + std::to_string(max_bytes + 1) +
                              " bytes including its zero",
             std::to_string(length));
    }
    Need(field, static_cast<std::size_t>(length));
    if (data_[pos_ + static_cast<std::size_t>(length) - 1] != 0) {
      Refuse(Name(field), "a zero-terminated string", "no terminating zero");
    }
    pos_ += static_cast<std::size_t>(length);
  }

  // auth_t: source, stream_id, sequence, mac[32].
  void Auth(const WireLimits& limits) {
    String("auth.source", limits.max_string_bytes);
    Skip("auth.stream_id", kInt64);  // not a stamp: the fuzzer leaves the trailer alone
    Skip("auth.sequence", kInt64);
    Skip("auth.mac", kAuthMacBytes);
  }

  void End() {
    if (pos_ != size_) {
      Refuse(type_, std::to_string(pos_) + " bytes (one whole message)",
             std::to_string(size_) + " (" + std::to_string(size_ - pos_) +
                 " trailing bytes after the message)");
    }
  }

  std::string Name(const char* field) const { return type_ + "." + field; }

 private:
  void Record(WireField::Kind kind, const char* field, std::size_t count) {
    if (layout_ != nullptr) layout_->push_back({kind, Name(field), pos_, count});
  }

  void Need(const char* field, std::size_t bytes) const {
    if (bytes > size_ - pos_) {
      Refuse(Name(field), std::to_string(bytes) + " more bytes",
             std::to_string(size_ - pos_) + " (the message is truncated or a count is wrong)");
    }
  }

  uint64_t ReadUnsigned(std::size_t bytes) {
    uint64_t value = 0;
    for (std::size_t i = 0; i < bytes; ++i) value = (value << 8) | data_[pos_ + i];
    pos_ += bytes;
    return value;
  }

  static std::string Hex(uint64_t value) {
    static const char* digits = "0123456789abcdef";
    std::string text = "0x";
    for (int shift = 60; shift >= 0; shift -= 4) text += digits[(value >> shift) & 0xF];
    return text;
  }

  const uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::string type_;
  WireLayout* layout_;
};

std::string Joints(const WireLimits& limits) {
  return "at most " + std::to_string(limits.max_joints) + " joints";
}
std::string Features(const WireLimits& limits) {
  return "at most " + std::to_string(limits.max_features) + " features";
}

}  // namespace

void WireLimits::Validate() const {
  auto positive = [](const char* name, int value) {
    if (value <= 0) Refuse(std::string("WireLimits.") + name, "> 0", std::to_string(value));
  };
  positive("max_joints", max_joints);
  positive("max_features", max_features);
  positive("max_image_width", max_image_width);
  positive("max_image_height", max_image_height);
  positive("max_image_bytes", max_image_bytes);
  positive("max_string_bytes", max_string_bytes);
  positive("max_health_inputs", max_health_inputs);
}

template <>
void CheckWire<robot_command_t>(const void* data, std::size_t size, const WireLimits& limits,
                            WireLayout* layout) {
  WireCursor wire(data, size, "robot_command_t", layout);
  wire.Fingerprint(robot_command_t::getHash());
  wire.Stamp("utime");
  wire.Stamp("source_utime");
  const int32_t n = wire.Count("num_joints", limits.max_joints, Joints(limits));
  wire.Doubles("position", n);
  wire.Doubles("velocity", n);
  wire.Auth(limits);
  wire.End();
}

template <>
void CheckWire<robot_status_t>(const void* data, std::size_t size, const WireLimits& limits,
                            WireLayout* layout) {
  WireCursor wire(data, size, "robot_status_t", layout);
  wire.Fingerprint(robot_status_t::getHash());
  wire.Stamp("utime");
  const int32_t n = wire.Count("num_joints", limits.max_joints, Joints(limits));
  wire.Doubles("position", n);
  wire.Doubles("velocity", n);
  wire.Doubles("commanded_position", n);
  wire.Skip("mode", kInt8);
  wire.Skip("fault_flags", kInt32);
  // commands_received, _rejected, _clamped, _stale, last_command_utime,
  // commands_unauthenticated, commands_foreign.
  wire.Skip("commands_*", 7 * kInt64);
  wire.String("command_source", limits.max_string_bytes);
  wire.String("last_refusal", limits.max_string_bytes);
  wire.Auth(limits);
  wire.End();
}

template <>
void CheckWire<sim_robot_truth_t>(const void* data, std::size_t size, const WireLimits& limits,
                            WireLayout* layout) {
  WireCursor wire(data, size, "sim_robot_truth_t", layout);
  wire.Fingerprint(sim_robot_truth_t::getHash());
  wire.Stamp("utime");
  const int32_t n = wire.Count("num_joints", limits.max_joints, Joints(limits));
  wire.Doubles("position", n);
  wire.Auth(limits);
  wire.End();
}

template <>
void CheckWire<image_t>(const void* data, std::size_t size, const WireLimits& limits,
                            WireLayout* layout) {
  WireCursor wire(data, size, "image_t", layout);
  wire.Fingerprint(image_t::getHash());
  wire.Stamp("utime");
  wire.Skip("seq", kInt64);
  const int32_t width = wire.Count("width", limits.max_image_width, "the camera's width at most");
  const int32_t height =
      wire.Count("height", limits.max_image_height, "the camera's height at most");
  const int32_t row_stride = wire.Int32("row_stride");
  if (row_stride < width || (height > 0 && row_stride > limits.max_image_bytes / height)) {
    Refuse(wire.Name("row_stride"),
           "width (" + std::to_string(width) + ") to max_image_bytes / height",
           std::to_string(row_stride));
  }
  wire.Skip("pixel_format", kInt8);
  const int32_t bytes = wire.Count("size", limits.max_image_bytes, "max_image_bytes");
  if (static_cast<int64_t>(bytes) != static_cast<int64_t>(row_stride) * height) {
    Refuse(wire.Name("size"),
           "row_stride x height = " + std::to_string(static_cast<int64_t>(row_stride) * height),
           std::to_string(bytes));
  }
  wire.Array("data", bytes, 1);
  wire.Auth(limits);
  wire.End();
}

template <>
void CheckWire<image_feature_t>(const void* data, std::size_t size, const WireLimits& /*limits*/,
                            WireLayout* layout) {
  WireCursor wire(data, size, "image_feature_t", layout);  // one feature encoded on its own
  wire.Fingerprint(image_feature_t::getHash());
  wire.Skip("fields", kImageFeatureBytes);
  wire.End();
}

template <>
void CheckWire<image_features_t>(const void* data, std::size_t size, const WireLimits& limits,
                            WireLayout* layout) {
  WireCursor wire(data, size, "image_features_t", layout);
  wire.Fingerprint(image_features_t::getHash());
  wire.Stamp("utime");
  wire.Stamp("publish_utime");
  wire.Skip("image_seq", kInt64);
  const int32_t n = wire.Count("num_features", limits.max_features, Features(limits));
  wire.Expect("features", static_cast<std::size_t>(n) * kImageFeatureBytes);
  for (int32_t i = 0; i < n; ++i) {
    wire.Skip("features.label", kInt32);
    wire.Doubles("features.u, v", 2);
    wire.Skip("features.found", kInt8);
    wire.Doubles("features.window_*, std_*", 4);
  }
  wire.Auth(limits);
  wire.End();
}

template <>
void CheckWire<target_pose_t>(const void* data, std::size_t size, const WireLimits& limits,
                            WireLayout* layout) {
  WireCursor wire(data, size, "target_pose_t", layout);
  wire.Fingerprint(target_pose_t::getHash());
  wire.Stamp("utime");
  wire.Stamp("publish_utime");
  wire.Skip("status", kInt8);
  wire.Skip("model_version", kInt32);
  wire.Doubles("p_EO, rpy_EO, velocity, std", 18);
  wire.Skip("num_features_used", kInt32);
  wire.Auth(limits);
  wire.End();
}

template <>
void CheckWire<target_model_t>(const void* data, std::size_t size, const WireLimits& limits,
                            WireLayout* layout) {
  WireCursor wire(data, size, "target_model_t", layout);
  wire.Fingerprint(target_model_t::getHash());
  wire.Stamp("utime");
  wire.Stamp("publish_utime");
  const int32_t n = wire.Count("num_features", limits.max_features, Features(limits));
  wire.Array("labels", n, kInt32);
  wire.Doubles("points_O", 3 * static_cast<int64_t>(n));
  wire.Doubles("std_O", 3 * static_cast<int64_t>(n));
  wire.Skip("update_count", kInt32);
  wire.Skip("model_version", kInt32);
  wire.Skip("converged", kInt8);
  wire.Doubles("converged_std", 1);
  wire.Skip("skips_*", 3 * kInt32);
  wire.String("last_skip_reason", limits.max_string_bytes);
  wire.Skip("origin_label, axis_label, plane_label", 3 * kInt32);
  wire.String("consistency_warning", limits.max_string_bytes);
  wire.Doubles("innovation_fit_px", 1);
  wire.Doubles("p_EC, rpy_EC, std_p_EC, std_theta_EC", 12);
  wire.Skip("hand_eye_state", kInt8);
  wire.String("hand_eye_message", limits.max_string_bytes);
  wire.Auth(limits);
  wire.End();
}

template <>
void CheckWire<servo_status_t>(const void* data, std::size_t size, const WireLimits& limits,
                            WireLayout* layout) {
  WireCursor wire(data, size, "servo_status_t", layout);
  wire.Fingerprint(servo_status_t::getHash());
  wire.Stamp("utime");
  wire.Stamp("publish_utime");
  wire.Skip("mode", kInt8);
  // error_translation[3], error_theta_u[3], two norms, desired_p_EO[3], desired_rpy_EO[3],
  // released_theta_u[3].
  wire.Doubles("error_*, desired_*, released_theta_u", 17);
  wire.Skip("reason", kInt8);
  wire.String("message", limits.max_string_bytes);
  wire.Auth(limits);
  wire.End();
}

template <>
void CheckWire<sim_truth_t>(const void* data, std::size_t size, const WireLimits& limits,
                            WireLayout* layout) {
  WireCursor wire(data, size, "sim_truth_t", layout);
  wire.Fingerprint(sim_truth_t::getHash());
  wire.Stamp("utime");
  wire.Skip("image_seq", kInt64);
  wire.Doubles("p_EO, rpy_EO, p_BC, rpy_BC", 12);
  const int32_t n = wire.Count("num_features", limits.max_features, Features(limits));
  wire.Array("labels", n, kInt32);
  wire.Doubles("points_O", 3 * static_cast<int64_t>(n));
  wire.Doubles("u", n);
  wire.Doubles("v", n);
  wire.Array("visible", n, kInt8);
  wire.Auth(limits);
  wire.End();
}

template <>
void CheckWire<process_health_t>(const void* data, std::size_t size, const WireLimits& limits,
                            WireLayout* layout) {
  WireCursor wire(data, size, "process_health_t", layout);
  wire.Fingerprint(process_health_t::getHash());
  wire.Stamp("utime");
  wire.String("process", limits.max_string_bytes);
  wire.Skip("pid", kInt32);
  wire.Doubles("uptime", 1);
  wire.String("note", limits.max_string_bytes);
  const int32_t n = wire.Count("num_inputs", limits.max_health_inputs, "max_health_inputs");
  for (int32_t i = 0; i < n; ++i) {
    wire.String("inputs.channel", limits.max_string_bytes);
    wire.Skip("inputs.counts", 8 * kInt64);
    wire.String("inputs.stream_source", limits.max_string_bytes);
    wire.String("inputs.last_refusal", limits.max_string_bytes);
  }
  wire.Auth(limits);
  wire.End();
}

}  // namespace pbvs
