#include "sim/robot/encoder_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace pbvs {
namespace {

void CheckNonNegative(const std::string& where, double value, const std::string& unit) {
  if (!std::isfinite(value) || value < 0.0) {
    std::ostringstream received;
    received << value;
    throw std::invalid_argument(where + ": expected a finite value >= 0 " + unit + ", received " +
                                received.str());
  }
}

}  // namespace

void EncoderModelOptions::Validate() const {
  CheckNonNegative("EncoderModelOptions.resolution", resolution, "rad");
  CheckNonNegative("EncoderModelOptions.noise_std", noise_std, "rad");
  CheckNonNegative("EncoderModelOptions.velocity_filter_time_constant",
                   velocity_filter_time_constant, "s");
}

EncoderModel::EncoderModel(const EncoderModelOptions& options, int num_joints)
    : options_(options), num_joints_(num_joints), random_(options.seed) {
  options_.Validate();
  if (num_joints < 1) {
    throw std::invalid_argument("EncoderModel: expected at least 1 joint, received " +
                                std::to_string(num_joints));
  }
}

Eigen::VectorXd EncoderModel::Quantise(const Eigen::VectorXd& q) const {
  if (options_.resolution == 0.0) return q;
  Eigen::VectorXd counts = (q / options_.resolution).array().round();
  return counts * options_.resolution;
}

EncoderReading EncoderModel::Read(const Eigen::VectorXd& true_position, int64_t utime) {
  if (true_position.size() != num_joints_) {
    throw std::invalid_argument("EncoderModel::Read: expected " + std::to_string(num_joints_) +
                                " joint angles, received " + std::to_string(true_position.size()));
  }
  Eigen::VectorXd sensed = true_position;
  if (options_.noise_std > 0.0) {
    for (int i = 0; i < num_joints_; ++i) sensed[i] += options_.noise_std * noise_(random_);
  }
  EncoderReading reading;
  reading.utime = utime;
  reading.position = Quantise(sensed);
  if (!has_previous_) {
    reading.velocity = Eigen::VectorXd::Zero(num_joints_);
  } else if (utime <= previous_.utime) {
    reading.velocity = previous_.velocity;
  } else {
    const double dt = static_cast<double>(utime - previous_.utime) * 1e-6;
    const Eigen::VectorXd raw = (reading.position - previous_.position) / dt;
    // Backward-Euler first-order low-pass: stable for any read interval (reads need not be
    // periodic) and the raw difference when tau = 0.
    const double alpha = dt / (options_.velocity_filter_time_constant + dt);
    reading.velocity = previous_.velocity + alpha * (raw - previous_.velocity);
  }
  previous_ = reading;
  has_previous_ = true;
  return reading;
}

}  // namespace pbvs
