#include "sim/robot/encoder_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "test_support/test_checks.h"

namespace pbvs {
namespace {

constexpr double kResolution = 1e-4;       // rad, config/robot.yaml's
constexpr int64_t kT0 = 1700000000000000;  // us, an arbitrary bus time

EncoderModelOptions Options(double resolution, double noise_std = 0.0, uint64_t seed = 0) {
  EncoderModelOptions options;
  options.resolution = resolution;
  options.noise_std = noise_std;
  options.seed = seed;
  return options;
}

TEST(EncoderModelTest, QuantisesToTheNearestCount) {
  EncoderModel encoder(Options(kResolution), 3);
  const EncoderReading reading = encoder.Read(Eigen::Vector3d(0.12344, -0.12346, 0.0), kT0);
  EXPECT_EQ(reading.utime, kT0);
  EXPECT_DOUBLE_EQ(reading.position[0], 0.1234);
  EXPECT_DOUBLE_EQ(reading.position[1], -0.1235);
  EXPECT_EQ(reading.position[2], 0.0);
}

TEST(EncoderModelTest, ReadingsLieOnTheGridWithinHalfACount) {
  EncoderModel encoder(Options(kResolution), 5);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd q(5);
    for (int i = 0; i < 5; ++i) q[i] = angle(random);
    const Eigen::VectorXd measured = encoder.Read(q, kT0 + trial * 10000).position;
    for (int i = 0; i < 5; ++i) {
      EXPECT_LE(std::abs(measured[i] - q[i]), 0.5 * kResolution + 1e-15);
      const double counts = measured[i] / kResolution;
      EXPECT_NEAR(counts, std::round(counts), 1e-6);
    }
  }
}

TEST(EncoderModelTest, ZeroResolutionIsAnIdealEncoder) {
  EncoderModel encoder(Options(0.0), 2);
  const Eigen::Vector2d q(0.123456789, -2.0);
  EXPECT_EQ(encoder.Read(q, kT0).position, Eigen::VectorXd(q));
}

TEST(EncoderModelTest, VelocityIsTheFilteredDifferenceOfReadings) {
  EncoderModelOptions raw_options = Options(kResolution);
  raw_options.velocity_filter_time_constant = 0.0;
  EncoderModel raw(raw_options, 1);
  EncoderModel filtered(Options(kResolution), 1);  // tau = 10 ms
  const double speed = 0.5;                        // rad/s
  EncoderReading raw_reading, filtered_reading;
  for (int k = 0; k <= 100; ++k) {  // 1 s at 100 Hz
    const int64_t utime = kT0 + k * 10000;
    const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 0.1 + speed * k * 0.01);
    raw_reading = raw.Read(q, utime);
    filtered_reading = filtered.Read(q, utime);
    if (k == 0) {
      EXPECT_EQ(raw_reading.velocity[0], 0.0);  // nothing to differentiate yet
      EXPECT_EQ(filtered_reading.velocity[0], 0.0);
    }
    if (k == 1) {  // alpha = 10 / (10 + 10) = 0.5 of the first difference
      EXPECT_NEAR(filtered_reading.velocity[0], 0.5 * raw_reading.velocity[0], 1e-12);
    }
  }
  // One count over 10 ms is 0.01 rad/s of quantisation on the raw difference.
  EXPECT_NEAR(raw_reading.velocity[0], speed, kResolution / 0.01 + 1e-9);
  EXPECT_NEAR(filtered_reading.velocity[0], speed, kResolution / 0.01 + 1e-9);
}

TEST(EncoderModelTest, RereadingAtTheSameTimeKeepsTheVelocity) {
  EncoderModel encoder(Options(0.0), 1);
  encoder.Read(Eigen::VectorXd::Constant(1, 0.0), kT0);
  const double v = encoder.Read(Eigen::VectorXd::Constant(1, 0.01), kT0 + 10000).velocity[0];
  EXPECT_GT(v, 0.0);
  EXPECT_EQ(encoder.Read(Eigen::VectorXd::Constant(1, 0.5), kT0 + 10000).velocity[0], v);
}

TEST(EncoderModelTest, NoiseIsSeededAndHasTheConfiguredStd) {
  const double noise_std = 1e-3;
  EncoderModel a(Options(0.0, noise_std, 42), 1);
  EncoderModel b(Options(0.0, noise_std, 42), 1);
  EncoderModel c(Options(0.0, noise_std, 43), 1);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 0.25);
  double sum = 0.0, sum_squares = 0.0;
  bool c_differs = false;
  const int samples = 20000;
  for (int k = 0; k < samples; ++k) {
    const double ma = a.Read(q, kT0 + k).position[0];
    EXPECT_EQ(ma, b.Read(q, kT0 + k).position[0]);
    c_differs |= ma != c.Read(q, kT0 + k).position[0];
    sum += ma - q[0];
    sum_squares += (ma - q[0]) * (ma - q[0]);
  }
  EXPECT_TRUE(c_differs);
  const double mean = sum / samples;
  EXPECT_NEAR(mean, 0.0, 5.0 * noise_std / std::sqrt(samples));
  EXPECT_NEAR(std::sqrt(sum_squares / samples - mean * mean), noise_std, 0.03 * noise_std);
}

TEST(EncoderModelTest, NoisyReadingsStayOnTheGrid) {
  EncoderModel encoder(Options(kResolution, 3e-4, 1), 1);
  for (int k = 0; k < 100; ++k) {
    const double counts =
        encoder.Read(Eigen::VectorXd::Constant(1, 0.3), kT0 + k).position[0] / kResolution;
    EXPECT_NEAR(counts, std::round(counts), 1e-6);
  }
}

TEST(EncoderModelTest, RejectsBadOptionsAndSizes) {
  test::ExpectThrowWithMessage<std::invalid_argument>([] { EncoderModel(Options(-1e-4), 1); },
                                                      {"resolution", ">= 0", "-0.0001"});
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [] { EncoderModel(Options(0.0, std::nan("")), 1); }, {"noise_std", "nan"});
  EncoderModel encoder(Options(kResolution), 5);
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { encoder.Read(Eigen::Vector3d::Zero(), kT0); }, {"5 joint angles", "received 3"});
}

}  // namespace
}  // namespace pbvs
