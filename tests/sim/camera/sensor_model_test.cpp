#include "sim/camera/sensor_model.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace pbvs {
namespace {

FloatImage Constant(float value, int width = 640, int height = 480) {
  FloatImage image;
  image.width = width;
  image.height = height;
  image.pixels.assign(static_cast<size_t>(width) * height, value);
  return image;
}

TEST(SensorModelTest, NoiseIsGaussianWithTheConfiguredStd) {
  SensorOptions options;
  options.noise_std = 2.0;
  SensorModel sensor(options);
  const GrayImage image = sensor.Apply(Constant(100.0f));
  double sum = 0.0, sum_sq = 0.0;
  int within_two = 0;
  for (const uint8_t value : image.pixels) {
    const double d = static_cast<double>(value) - 100.0;
    sum += d;
    sum_sq += d * d;
    if (std::abs(d) <= 2.0) ++within_two;
  }
  const double n = static_cast<double>(image.pixels.size());
  EXPECT_NEAR(sum / n, 0.0, 0.02);
  // Rounding to whole levels adds 1/12 to the variance (Sheppard).
  EXPECT_NEAR(std::sqrt(sum_sq / n), std::sqrt(4.0 + 1.0 / 12.0), 0.02);
  // |round(n)| <= 2 iff |n| < 2.5 = 1.25 sigma: P = 0.7887 for a Gaussian (a uniform or
  // triangular law of the same std would give 0.72 or 0.80).
  EXPECT_NEAR(within_two / n, 0.7887, 0.005);
}

TEST(SensorModelTest, SeedMakesItReproducible) {
  SensorOptions options;
  options.seed = 42;
  const GrayImage a = SensorModel(options).Apply(Constant(100.0f, 64, 48));
  const GrayImage b = SensorModel(options).Apply(Constant(100.0f, 64, 48));
  options.seed = 43;
  const GrayImage c = SensorModel(options).Apply(Constant(100.0f, 64, 48));
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_NE(a.pixels, c.pixels);
  // Consecutive frames of one sensor differ.
  SensorModel sensor(options);
  EXPECT_NE(sensor.Apply(Constant(100.0f, 64, 48)).pixels,
            sensor.Apply(Constant(100.0f, 64, 48)).pixels);
}

TEST(SensorModelTest, QuantisesAndClampsTo8Bits) {
  SensorOptions options;
  options.noise_std = 0.0;
  SensorModel sensor(options);
  FloatImage image = Constant(0.0f, 5, 1);
  image.pixels = {100.4f, 100.6f, -5.0f, 300.0f, 254.9f};
  const GrayImage out = sensor.Apply(image);
  EXPECT_EQ(out.width, 5);
  EXPECT_EQ(out.height, 1);
  EXPECT_EQ(out.pixels, (std::vector<uint8_t>{100, 101, 0, 255, 255}));

  options.noise_std = 20.0;
  SensorModel noisy(options);
  const GrayImage dark = noisy.Apply(Constant(1.0f, 100, 100));
  const GrayImage bright = noisy.Apply(Constant(254.0f, 100, 100));
  int zeros = 0, full = 0;
  for (uint8_t v : dark.pixels) zeros += v == 0;
  for (uint8_t v : bright.pixels) full += v == 255;
  // About half of each clips (no wrap-around to the other end).
  EXPECT_NEAR(zeros / 1e4, 0.49, 0.03);
  EXPECT_NEAR(full / 1e4, 0.49, 0.03);
}

TEST(SensorModelTest, BlurIsANormalisedGaussian) {
  const std::vector<float> kernel = GaussianKernel(1.5);
  ASSERT_EQ(kernel.size(), 11u);  // radius ceil(4.5) = 5
  double sum = 0.0, second = 0.0;
  for (int i = 0; i < 11; ++i) {
    sum += kernel[i];
    second += kernel[i] * (i - 5.0) * (i - 5.0);
  }
  EXPECT_NEAR(sum, 1.0, 1e-6);
  EXPECT_NEAR(second, 1.5 * 1.5, 0.05 * 1.5 * 1.5);  // truncated at 3 sigma

  FloatImage impulse = Constant(0.0f, 41, 41);
  impulse.pixels[20 * 41 + 20] = 1000.0f;
  const FloatImage blurred = Convolve(impulse, kernel);
  double total = 0.0, var_u = 0.0;
  for (int v = 0; v < 41; ++v) {
    for (int u = 0; u < 41; ++u) {
      total += blurred.at(u, v);
      var_u += blurred.at(u, v) * (u - 20.0) * (u - 20.0);
    }
  }
  EXPECT_NEAR(total, 1000.0, 1e-2);
  EXPECT_NEAR(var_u / total, 1.5 * 1.5, 0.05 * 1.5 * 1.5);
  EXPECT_NEAR(blurred.at(18, 20), blurred.at(20, 18), 1e-4);  // isotropic

  // A flat image stays flat, borders included (edge pixels repeat).
  SensorOptions options;
  options.noise_std = 0.0;
  options.blur_sigma = 2.0;
  const GrayImage flat = SensorModel(options).Apply(Constant(77.0f, 32, 24));
  for (uint8_t v : flat.pixels) EXPECT_EQ(v, 77);
}

TEST(SensorModelTest, RejectsBadOptionsAndImages) {
  SensorOptions options;
  options.noise_std = -1.0;
  EXPECT_THROW(SensorModel{options}, std::invalid_argument);
  options.noise_std = 1.0;
  options.blur_sigma = -0.5;
  EXPECT_THROW(SensorModel{options}, std::invalid_argument);
  SensorModel sensor{SensorOptions{}};
  FloatImage broken = Constant(1.0f, 4, 4);
  broken.pixels.pop_back();
  EXPECT_THROW(sensor.Apply(broken), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
