#pragma once
// Shared checks for the LCM translators. Every failure throws std::invalid_argument with
//   "<message>.<field>: expected <what was expected>, received <what arrived>"
// (Drake style), so a bad message on the bus is reported by name, not as a NaN downstream.
// Internal to lib/lcm_bridge: the public API is the *_translators.h headers.

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "geometry/pose.h"

namespace pbvs {
namespace lcm_bridge_internal {

// Throws std::invalid_argument("<where>: expected <expected>, received <received>").
[[noreturn]] void ThrowExpected(const std::string& where, const std::string& expected,
                                const std::string& received);

// "field[index]", for naming one element in a message.
std::string Indexed(const std::string& field, int index);


// value must be finite.
void CheckFinite(const std::string& where, double value);
// Every values[i] must be finite (and >= 0 if non_negative); names the first bad index.
void CheckFiniteArray(const std::string& where, const double* values, int count,
                      bool non_negative = false);

// An LCM array must hold exactly the number of entries its size field says (encode() reads
// `expected` entries whatever the vector's size, so a mismatch is out-of-bounds access).
void CheckArraySize(const std::string& where, std::size_t actual, int64_t expected,
                    const std::string& size_field);
// Rows of a [n][3] LCM array: exactly 3 entries each, all finite (and >= 0 if non_negative).
void CheckRowsOfThree(const std::string& where, const std::vector<std::vector<double>>& rows,
                      bool non_negative = false);

// value >= 0 (counts, sizes, times in us).
void CheckNonNegative(const std::string& where, int64_t value);

// value must be one of the consecutive enum values 0 .. names.size() - 1; names are the
// LCM constant names, printed in the message.
void CheckEnumValue(const std::string& where, int value, std::initializer_list<const char*> names);

// No label may appear twice. Element i is named where[i]element_suffix in the message.
void CheckUniqueLabels(const std::string& where, const std::vector<int32_t>& labels,
                       const std::string& element_suffix = "");

// X from the p / rpy pair of a message (rpy as in RotationFromRpy). Both must be finite.
Pose PoseFromFields(const std::string& p_where, const double p[3], const std::string& rpy_where,
                    const double rpy[3]);
// Writes X as a p / rpy pair. X's rotation must be a rotation and its translation finite.
void PoseToFields(const std::string& what, const Pose& X, double p[3], double rpy[3]);

}  // namespace lcm_bridge_internal
// Text for (or from) an LCM string field: control bytes (NUL above all: LCM's encoder would
// stop at it and write fewer bytes than it announced) become '?', and the text is cut to
// max_bytes. Text taken from a message (a publisher's source, a reason quoting one) passes
// through here before it is logged, republished or shown.
std::string LcmText(const std::string& text, std::size_t max_bytes = 4096);

}  // namespace pbvs
