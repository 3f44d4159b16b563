#pragma once
// The camera's sensor: optional Gaussian blur (optics, defocus), additive Gaussian noise in
// grey levels (shot and read noise, lumped), then 8-bit quantisation with clamping to
// [0, 255]. Seeded, so a run is reproducible.

#include <cstdint>
#include <random>
#include <vector>

#include "sim/camera/render_scene.h"
#include "lcm_bridge/bus_types.h"

namespace pbvs {

struct SensorOptions {
  double noise_std = 2.0;   // grey levels, >= 0 (0 = no noise)
  double blur_sigma = 0.0;  // pixels, >= 0 (0 = no blur)
  uint64_t seed = 1;
  // Throws std::invalid_argument naming the field.
  void Validate() const;
};

class SensorModel {
 public:
  explicit SensorModel(const SensorOptions& options);

  // Blur, noise, round and clamp. Only image.width, height and pixels are set.
  GrayImage Apply(const FloatImage& irradiance);

  const SensorOptions& options() const { return options_; }

 private:
  SensorOptions options_;
  std::vector<float> kernel_;  // normalised 1-D Gaussian, 2 * radius + 1 taps; empty if off
  std::mt19937_64 rng_;
  const std::vector<float>* normal_table_ = nullptr;  // see sensor_model.cpp; null if off
};

// Normalised 1-D Gaussian taps for sigma (pixels > 0): radius ceil(3 sigma), exposed for
// tests.
std::vector<float> GaussianKernel(double sigma);

// Separable convolution with `kernel` (odd size), edge pixels repeated. Exposed for tests.
FloatImage Convolve(const FloatImage& image, const std::vector<float>& kernel);

}  // namespace pbvs
