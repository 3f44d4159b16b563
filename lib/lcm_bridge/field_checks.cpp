#include "lcm_bridge/field_checks.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "geometry/roll_pitch_yaw.h"

namespace pbvs {
namespace lcm_bridge_internal {
namespace {

std::string NumberToString(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

}  // namespace

void ThrowExpected(const std::string& where, const std::string& expected,
                   const std::string& received) {
  throw std::invalid_argument(where + ": expected " + expected + ", received " + received);
}

std::string Indexed(const std::string& field, int index) {
  return field + "[" + std::to_string(index) + "]";
}

void CheckFinite(const std::string& where, double value) {
  if (!std::isfinite(value)) ThrowExpected(where, "a finite number", NumberToString(value));
}

void CheckFiniteArray(const std::string& where, const double* values, int count,
                      bool non_negative) {
  for (int i = 0; i < count; ++i) {
    if (!std::isfinite(values[i])) {
      ThrowExpected(Indexed(where, i), "a finite number", NumberToString(values[i]));
    }
    if (non_negative && values[i] < 0.0) {
      ThrowExpected(Indexed(where, i), "a number >= 0", NumberToString(values[i]));
    }
  }
}

void CheckArraySize(const std::string& where, std::size_t actual, int64_t expected,
                    const std::string& size_field) {
  if (static_cast<int64_t>(actual) != expected) {
    ThrowExpected(where,
                  std::to_string(expected) + " entries (" + size_field + " = " +
                      std::to_string(expected) + ")",
                  std::to_string(actual));
  }
}

void CheckRowsOfThree(const std::string& where, const std::vector<std::vector<double>>& rows,
                      bool non_negative) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string row_where = Indexed(where, static_cast<int>(i));
    if (rows[i].size() != 3) {
      ThrowExpected(row_where, "3 entries", std::to_string(rows[i].size()));
    }
    CheckFiniteArray(row_where, rows[i].data(), 3, non_negative);
  }
}

void CheckNonNegative(const std::string& where, int64_t value) {
  if (value < 0) ThrowExpected(where, "a value >= 0", std::to_string(value));
}

void CheckEnumValue(const std::string& where, int value,
                    std::initializer_list<const char*> names) {
  if (value >= 0 && value < static_cast<int>(names.size())) return;
  std::string expected = "one of";
  int index = 0;
  for (const char* name : names) {
    expected += std::string(index == 0 ? " " : ", ") + name + " (" + std::to_string(index) + ")";
    ++index;
  }
  ThrowExpected(where, expected, std::to_string(value));
}

void CheckUniqueLabels(const std::string& where, const std::vector<int32_t>& labels,
                       const std::string& element_suffix) {
  std::unordered_map<int32_t, int> first_index;
  for (int i = 0; i < static_cast<int>(labels.size()); ++i) {
    const auto [it, inserted] = first_index.emplace(labels[i], i);
    if (!inserted) {
      ThrowExpected(Indexed(where, i) + element_suffix, "unique labels",
                    "label " + std::to_string(labels[i]) + " again (first at " +
                        Indexed(where, it->second) + element_suffix + ")");
    }
  }
}

Pose PoseFromFields(const std::string& p_where, const double p[3], const std::string& rpy_where,
                    const double rpy[3]) {
  CheckFiniteArray(p_where, p, 3);
  CheckFiniteArray(rpy_where, rpy, 3);
  return MakePose(RotationFromRpy(Vector3(rpy[0], rpy[1], rpy[2])), Vector3(p[0], p[1], p[2]));
}

void PoseToFields(const std::string& what, const Pose& X, double p[3], double rpy[3]) {
  // A non-rotation would be published as some unrelated rpy without any sign of trouble.
  CheckRotation(X.linear(), what.c_str());
  const Vector3 p_AB = X.translation();
  CheckFiniteArray(what + " translation", p_AB.data(), 3);
  const Vector3 rpy_AB = RpyFromRotation(X.linear());
  for (int i = 0; i < 3; ++i) {
    p[i] = p_AB[i];
    rpy[i] = rpy_AB[i];
  }
}

}  // namespace lcm_bridge_internal

std::string LcmText(const std::string& text, std::size_t max_bytes) {
  std::string clean = text.substr(0, max_bytes);
  for (char& c : clean) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) c = '?';
  }
  return clean;
}

}  // namespace pbvs
