#pragma once
// Bounded decoding (docs/DESIGN.md, "The bus is hostile"): before a generated lcm-gen decoder
// sees a buffer, CheckWire walks the encoded bytes of the message type it claims to be and
// checks the fingerprint, every array count and string length against the bytes that are
// actually there and against the receiver's limits, and that nothing trails the message.
//
// Why: LCM 1.3.1's generated C++ decoders resize every array to the count they read before
// they check that the buffer holds that many elements, and compute the byte size in an int
// that overflows from 2^28 elements: a 44-byte message can make a process allocate 2 GB or
// read past its buffer. A buffer that passes CheckWire decodes with allocations bounded by
// its own size.
//
// The layouts below are those of lcm_types/*.lcm (big-endian, an 8-byte fingerprint first,
// nested structs without one, strings as int32 length including the terminating zero, then
// the bytes and the zero). wire_check_test.cpp checks each one against the generated encoder.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pbvs {

class image_feature_t;
class image_features_t;
class image_t;
class process_health_t;
class robot_command_t;
class robot_status_t;
class servo_status_t;
class sim_robot_truth_t;
class sim_truth_t;
class target_model_t;
class target_pose_t;

// What a receiver accepts at most; counts beyond these are refused before anything is
// allocated. Defaults hold for any arm, target and camera this project configures; a process
// narrows them from its configs (BusLimitsFor in lcm_bridge/bus_gate.h).
struct WireLimits {
  int max_joints = 16;           // ROBOT_* / SIM_ROBOT_TRUTH num_joints
  int max_features = 256;        // IMAGE_FEATURES, TARGET_MODEL, SIM_TRUTH num_features
  int max_image_width = 8192;    // CAMERA_IMAGE, pixels
  int max_image_height = 8192;   // pixels
  int max_image_bytes = 1 << 26; // CAMERA_IMAGE size (64 MiB)
  int max_string_bytes = 4096;   // any string field, bytes without the terminating zero
  int max_health_inputs = 64;    // PBVS_HEALTH num_inputs
  // Throws std::invalid_argument naming the field if a limit is not positive.
  void Validate() const;
};

// Where the variable parts of an encoded message are, as CheckWire walked them: what the
// fuzzer (bus/message_fuzzer.h) aims at.
struct WireField {
  enum Kind { kCount, kStringLength, kStamp, kDoubles };
  Kind kind = kCount;
  std::string name;        // e.g. "robot_command_t.num_joints"
  std::size_t offset = 0;  // of the field's first byte (a big-endian int32, int64 or doubles)
  std::size_t count = 1;   // kDoubles: how many
};
using WireLayout = std::vector<WireField>;

// Throws std::invalid_argument("<type>.<field>: expected ..., received ...") unless
// data[0, size) is exactly one encoded Message within limits. Specialised for every project
// message type (wire_check.cpp). If layout is given, the fields walked are appended to it.
template <typename Message>
void CheckWire(const void* data, std::size_t size, const WireLimits& limits,
               WireLayout* layout = nullptr);

// The byte offset of auth.mac in a buffer that passed CheckWire: always size - 32.
inline constexpr std::size_t kAuthMacBytes = 32;

}  // namespace pbvs
