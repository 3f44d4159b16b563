#include "sim/camera/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pbvs {
namespace {

// Noise comes from a table of 2^16 equiprobable standard-normal quantiles indexed by 16
// random bits, four samples per 64-bit draw: std::normal_distribution costs ~5 ms for a
// 640 x 480 frame, the table ~1 ms. The table's levels are 2^-16 apart in probability and
// its tails stop at 4.3 sigma (probability 2e-5), invisible once the result is rounded to
// whole grey levels.
constexpr int kNormalTableBits = 16;

// Inverse of the standard normal CDF by bisection on erfc: slow but exact to double
// precision after 64 halvings of [-10, 10].
double NormalQuantile(double p) {
  double lo = -10.0, hi = 10.0;
  for (int i = 0; i < 64; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double cdf = 0.5 * std::erfc(-mid / std::sqrt(2.0));
    (cdf < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Built once per process (~30 ms) and shared by every SensorModel.
const std::vector<float>& NormalTable() {
  static const std::vector<float> table = [] {
    const int size = 1 << kNormalTableBits;
    std::vector<float> values(size);
    for (int i = 0; i < size / 2; ++i) {
      const double z = NormalQuantile((i + 0.5) / size);
      values[i] = static_cast<float>(z);
      values[size - 1 - i] = static_cast<float>(-z);  // exact symmetry: zero mean
    }
    return values;
  }();
  return table;
}

}  // namespace

void SensorOptions::Validate() const {
  if (!(noise_std >= 0.0) || !std::isfinite(noise_std)) {
    throw std::invalid_argument("SensorOptions.noise_std: expected a std >= 0 grey levels, "
                                "received " + std::to_string(noise_std));
  }
  if (!(blur_sigma >= 0.0) || !(blur_sigma <= 20.0)) {
    throw std::invalid_argument("SensorOptions.blur_sigma: expected a std in [0, 20] pixels, "
                                "received " + std::to_string(blur_sigma));
  }
}

std::vector<float> GaussianKernel(double sigma) {
  if (!(sigma > 0.0) || !std::isfinite(sigma)) {
    throw std::invalid_argument("GaussianKernel: expected sigma > 0 pixels, received " +
                                std::to_string(sigma));
  }
  const int radius = static_cast<int>(std::ceil(3.0 * sigma));
  std::vector<float> kernel(2 * radius + 1);
  double sum = 0.0;
  for (int i = -radius; i <= radius; ++i) {
    const double w = std::exp(-0.5 * i * i / (sigma * sigma));
    kernel[i + radius] = static_cast<float>(w);
    sum += w;
  }
  for (float& w : kernel) w = static_cast<float>(w / sum);
  return kernel;
}

FloatImage Convolve(const FloatImage& image, const std::vector<float>& kernel) {
  if (kernel.size() % 2 != 1) {
    throw std::invalid_argument("Convolve: expected an odd kernel size, received " +
                                std::to_string(kernel.size()));
  }
  const int radius = static_cast<int>(kernel.size() / 2);
  const int w = image.width, h = image.height;
  FloatImage rows = image;
  for (int v = 0; v < h; ++v) {
    const float* in = image.pixels.data() + static_cast<size_t>(v) * w;
    float* out = rows.pixels.data() + static_cast<size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      float sum = 0.0f;
      for (int k = -radius; k <= radius; ++k) {
        sum += kernel[k + radius] * in[std::clamp(u + k, 0, w - 1)];
      }
      out[u] = sum;
    }
  }
  FloatImage result = rows;
  for (int v = 0; v < h; ++v) {
    float* out = result.pixels.data() + static_cast<size_t>(v) * w;
    std::fill(out, out + w, 0.0f);
    for (int k = -radius; k <= radius; ++k) {
      const float* in = rows.pixels.data() + static_cast<size_t>(std::clamp(v + k, 0, h - 1)) * w;
      const float weight = kernel[k + radius];
      for (int u = 0; u < w; ++u) out[u] += weight * in[u];
    }
  }
  return result;
}

SensorModel::SensorModel(const SensorOptions& options) : options_(options), rng_(options.seed) {
  options_.Validate();
  if (options_.blur_sigma > 0.0) kernel_ = GaussianKernel(options_.blur_sigma);
  if (options_.noise_std > 0.0) normal_table_ = &NormalTable();
}

GrayImage SensorModel::Apply(const FloatImage& irradiance) {
  if (irradiance.width <= 0 || irradiance.height <= 0 ||
      irradiance.pixels.size() != static_cast<size_t>(irradiance.width) * irradiance.height) {
    throw std::invalid_argument("SensorModel::Apply: expected width * height pixels, "
                                "received " + std::to_string(irradiance.width) + " x " +
                                std::to_string(irradiance.height) + " with " +
                                std::to_string(irradiance.pixels.size()));
  }
  const FloatImage blurred = kernel_.empty() ? FloatImage() : Convolve(irradiance, kernel_);
  const std::vector<float>& in = kernel_.empty() ? irradiance.pixels : blurred.pixels;
  GrayImage image;
  image.width = irradiance.width;
  image.height = irradiance.height;
  image.pixels.resize(in.size());
  const float noise_std = static_cast<float>(options_.noise_std);
  // Round half up after clamping: cheaper than nearbyint, which is a libm call without
  // SSE4.1, and identical for the non-negative values left after the clamp.
  const auto quantise = [](float value) {
    return static_cast<uint8_t>(std::clamp(value, 0.0f, 255.0f) + 0.5f);
  };
  if (normal_table_ == nullptr) {
    for (size_t i = 0; i < in.size(); ++i) image.pixels[i] = quantise(in[i]);
    return image;
  }
  constexpr uint64_t kMask = (uint64_t{1} << kNormalTableBits) - 1;
  size_t i = 0;
  while (i < in.size()) {
    uint64_t bits = rng_();
    for (int k = 0; k < 64 / kNormalTableBits && i < in.size(); ++k, ++i) {
      image.pixels[i] = quantise(in[i] + noise_std * (*normal_table_)[bits & kMask]);
      bits >>= kNormalTableBits;
    }
  }
  return image;
}

}  // namespace pbvs
