#include "lcm_bridge/image_translators.h"

#include <algorithm>
#include <cstdint>
#include <string>

#include "lcm_bridge/field_checks.h"

namespace pbvs {
namespace {

// The field checks and pose conversions every translator shares (field_checks.h).
using namespace lcm_bridge_internal;  // NOLINT(build/namespaces)

// Kept below INT32_MAX so that size fits its int32 field.
constexpr int64_t kMaxImageBytes = INT32_MAX;

void CheckPositiveDimension(const std::string& where, int32_t value) {
  if (value <= 0) ThrowExpected(where, "a size > 0 pixels", std::to_string(value));
}

void CheckImage(const image_t& message) {
  CheckNonNegative("image_t.utime", message.utime);
  CheckNonNegative("image_t.seq", message.seq);
  CheckPositiveDimension("image_t.width", message.width);
  CheckPositiveDimension("image_t.height", message.height);
  CheckEnumValue("image_t.pixel_format", message.pixel_format, {"PIXEL_FORMAT_GRAY8"});
  // GRAY8: one byte per pixel, so a row needs at least width bytes.
  if (message.row_stride < message.width) {
    ThrowExpected("image_t.row_stride", "at least width = " + std::to_string(message.width) +
                                            " bytes (GRAY8)",
                  std::to_string(message.row_stride));
  }
  const int64_t expected_size = static_cast<int64_t>(message.row_stride) * message.height;
  if (expected_size > kMaxImageBytes) {
    ThrowExpected("image_t.size", "row_stride * height <= " + std::to_string(kMaxImageBytes),
                  std::to_string(expected_size));
  }
  if (message.size != expected_size) {
    ThrowExpected("image_t.size",
                  "row_stride * height = " + std::to_string(message.row_stride) + " * " +
                      std::to_string(message.height) + " = " + std::to_string(expected_size) +
                      " bytes",
                  std::to_string(message.size));
  }
  if (static_cast<int64_t>(message.data.size()) != expected_size) {
    ThrowExpected("image_t.data", std::to_string(expected_size) + " bytes (size)",
                  std::to_string(message.data.size()));
  }
}

}  // namespace

GrayImage FromLcm(const image_t& message) {
  CheckImage(message);
  GrayImage image;
  image.utime = message.utime;
  image.seq = message.seq;
  image.width = message.width;
  image.height = message.height;
  if (message.row_stride == message.width) {
    image.pixels = message.data;
  } else {
    image.pixels.resize(static_cast<std::size_t>(message.width) * message.height);
    for (int row = 0; row < message.height; ++row) {
      const auto row_begin =
          message.data.begin() + static_cast<std::ptrdiff_t>(row) * message.row_stride;
      std::copy(row_begin, row_begin + message.width,
                image.pixels.begin() + static_cast<std::ptrdiff_t>(row) * message.width);
    }
  }
  return image;
}

image_t ToLcm(const GrayImage& image) {
  CheckPositiveDimension("GrayImage.width", image.width);
  CheckPositiveDimension("GrayImage.height", image.height);
  const int64_t expected_size = static_cast<int64_t>(image.width) * image.height;
  if (static_cast<int64_t>(image.pixels.size()) != expected_size) {
    ThrowExpected("GrayImage.pixels",
                  "width * height = " + std::to_string(image.width) + " * " +
                      std::to_string(image.height) + " = " + std::to_string(expected_size) +
                      " bytes",
                  std::to_string(image.pixels.size()));
  }
  if (expected_size > kMaxImageBytes) {
    ThrowExpected("GrayImage.pixels", "at most " + std::to_string(kMaxImageBytes) + " bytes",
                  std::to_string(expected_size));
  }
  image_t message{};  // value-initialised: auth (set by the signer) starts zero
  message.utime = image.utime;
  message.seq = image.seq;
  message.width = image.width;
  message.height = image.height;
  message.row_stride = image.width;
  message.pixel_format = image_t::PIXEL_FORMAT_GRAY8;
  message.size = static_cast<int32_t>(expected_size);
  message.data = image.pixels;
  CheckImage(message);
  return message;
}

}  // namespace pbvs
