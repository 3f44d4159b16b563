#pragma once
// CAMERA_IMAGE (image_t) <-> GrayImage. Throws std::invalid_argument("...: expected X,
// received Y") on a malformed image rather than reading past its data.

#include "lcm_bridge/bus_types.h"
#include "pbvs/image_t.hpp"

namespace pbvs {

// Checks: width, height > 0; row_stride >= width; pixel_format == PIXEL_FORMAT_GRAY8;
// size == row_stride * height == data.size(); utime, seq >= 0. Row padding is dropped.
GrayImage FromLcm(const image_t& message);
// Sends the image unpadded (row_stride = width). Checks pixels.size() == width * height.
image_t ToLcm(const GrayImage& image);

}  // namespace pbvs
