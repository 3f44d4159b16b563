#include "lcm_bridge/image_translators.h"

#include <gtest/gtest.h>

#include "lcm_bridge/lcm_test_helpers.h"

namespace pbvs {
namespace {

// A small image whose every pixel differs from its neighbours, so a row or column mix-up
// cannot go unnoticed.
GrayImage MakeImage(int width = 7, int height = 5) {
  GrayImage image;
  image.utime = 1'700'000'000'000'000;
  image.seq = 42;
  image.width = width;
  image.height = height;
  image.pixels.resize(static_cast<std::size_t>(width) * height);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    image.pixels[i] = static_cast<uint8_t>((i * 37 + 11) % 256);
  }
  return image;
}

TEST(ImageTranslatorsTest, RoundTripThroughBytesIsExact) {
  const GrayImage sent = MakeImage(640, 480);
  const image_t message = ToLcm(sent);
  EXPECT_EQ(message.row_stride, 640);
  EXPECT_EQ(message.size, 640 * 480);
  EXPECT_EQ(message.pixel_format, image_t::PIXEL_FORMAT_GRAY8);
  const GrayImage received = FromLcm(test::EncodeDecode(message));
  EXPECT_EQ(received.utime, sent.utime);
  EXPECT_EQ(received.seq, sent.seq);
  EXPECT_EQ(received.width, sent.width);
  EXPECT_EQ(received.height, sent.height);
  EXPECT_EQ(received.pixels, sent.pixels);
}

TEST(ImageTranslatorsTest, FromLcmDropsRowPadding) {
  const GrayImage unpadded = MakeImage();
  image_t message = ToLcm(unpadded);
  // Re-lay the rows 10 bytes apart with junk in the padding, as a camera driver may.
  const int stride = unpadded.width + 3;
  message.row_stride = stride;
  message.size = stride * unpadded.height;
  message.data.assign(static_cast<std::size_t>(message.size), 0xEE);
  for (int v = 0; v < unpadded.height; ++v) {
    for (int u = 0; u < unpadded.width; ++u) {
      message.data[v * stride + u] = unpadded.pixels[v * unpadded.width + u];
    }
  }
  const GrayImage received = FromLcm(test::EncodeDecode(message));
  EXPECT_EQ(received.width, unpadded.width);
  EXPECT_EQ(received.height, unpadded.height);
  EXPECT_EQ(received.pixels, unpadded.pixels);
}

TEST(ImageTranslatorsTest, FromLcmRejectsMismatchedSizes) {
  const image_t good = ToLcm(MakeImage());
  image_t message = good;
  message.size -= 1;
  message.data.pop_back();
  EXPECT_REJECTED(FromLcm(message), "image_t.size: expected row_stride * height = 7 * 5 = 35");
  message = good;
  message.data.pop_back();  // size field still says 35
  EXPECT_REJECTED(FromLcm(message), "image_t.data: expected 35 bytes");
  message = good;
  message.height = 6;  // the data no longer covers the image
  EXPECT_REJECTED(FromLcm(message), "image_t.size");
  message = good;
  message.row_stride = 6;  // shorter than a row of GRAY8
  EXPECT_REJECTED(FromLcm(message), "image_t.row_stride: expected at least width = 7");
}

TEST(ImageTranslatorsTest, FromLcmRejectsBadDimensionsAndFormats) {
  const image_t good = ToLcm(MakeImage());
  image_t message = good;
  message.width = -7;
  EXPECT_REJECTED(FromLcm(message), "image_t.width: expected a size > 0");
  message = good;
  message.height = 0;
  EXPECT_REJECTED(FromLcm(message), "image_t.height");
  message = good;
  message.pixel_format = 3;
  EXPECT_REJECTED(FromLcm(message),
                  "image_t.pixel_format: expected one of PIXEL_FORMAT_GRAY8 (0), received 3");
  message = good;
  message.seq = -1;
  EXPECT_REJECTED(FromLcm(message), "image_t.seq");
  // row_stride * height would overflow the int32 size field.
  message = good;
  message.row_stride = 1 << 20;
  message.height = 1 << 12;
  EXPECT_REJECTED(FromLcm(message), "image_t.size");
}

TEST(ImageTranslatorsTest, ToLcmRefusesInconsistentImages) {
  GrayImage image = MakeImage();
  image.pixels.pop_back();
  EXPECT_REJECTED(ToLcm(image), "GrayImage.pixels: expected width * height = 7 * 5 = 35");
  image = MakeImage();
  image.width = -1;
  EXPECT_REJECTED(ToLcm(image), "GrayImage.width");
  image = MakeImage();
  image.height = 0;
  image.pixels.clear();
  EXPECT_REJECTED(ToLcm(image), "GrayImage.height");
}

}  // namespace
}  // namespace pbvs
