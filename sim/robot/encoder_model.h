#pragma once
// The joint encoders of the simulated arm: what a driver would read from the counters.
// A reading is the true angle plus optional Gaussian noise, rounded to whole counts of
// `resolution` (so measured angles lie on the encoder grid, as a real counter's do), and a
// velocity estimate, the low-pass filtered difference of successive readings (the usual
// estimate of a driver that has no tachometer).

#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace pbvs {

struct EncoderModelOptions {
  double resolution = 0.0;  // rad per count; 0 = ideal encoders (no quantisation)
  double noise_std = 0.0;   // rad, std of the Gaussian added before quantisation; 0 = none
  uint64_t seed = 0;        // of the noise
  // s; first-order low-pass time constant of the velocity estimate, 0 = raw difference.
  double velocity_filter_time_constant = 0.01;

  // Throws std::invalid_argument ("...: expected X, received Y") unless every value is
  // finite and >= 0.
  void Validate() const;
};

struct EncoderReading {
  int64_t utime = 0;         // us; read time
  Eigen::VectorXd position;  // rad, quantised
  Eigen::VectorXd velocity;  // rad/s, estimated
};

class EncoderModel {
 public:
  EncoderModel(const EncoderModelOptions& options, int num_joints);

  // Reads the encoders at utime (us) while the joints are at true_position (rad). The first
  // reading's velocity is 0; a reading at the same or an earlier utime than the previous one
  // keeps the previous velocity estimate (no time has passed to differentiate over).
  // Throws std::invalid_argument if true_position has the wrong size.
  EncoderReading Read(const Eigen::VectorXd& true_position, int64_t utime);

  // q rounded to the nearest whole count (q itself when resolution is 0).
  Eigen::VectorXd Quantise(const Eigen::VectorXd& q) const;

  const EncoderModelOptions& options() const { return options_; }

 private:
  EncoderModelOptions options_;
  int num_joints_ = 0;
  std::mt19937_64 random_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  bool has_previous_ = false;
  EncoderReading previous_;
};

}  // namespace pbvs
