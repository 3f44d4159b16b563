#include "estimator_node/joint_history.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_support/test_checks.h"

namespace pbvs {
namespace {

JointVector Q(double a, double b) {
  JointVector q(2);
  q << a, b;
  return q;
}

TEST(JointHistoryTest, InterpolatesLinearlyBetweenTheSamplesAround) {
  JointHistory history(2, {});
  EXPECT_EQ(history.At(0).lookup, JointLookup::kEmpty);
  ASSERT_TRUE(history.Add(1000, Q(0.0, 1.0)));
  ASSERT_TRUE(history.Add(2000, Q(1.0, 0.0)));
  ASSERT_TRUE(history.Add(4000, Q(3.0, -1.0)));
  JointQuery query = history.At(1250);
  ASSERT_EQ(query.lookup, JointLookup::kInterpolated);
  EXPECT_NEAR(query.position[0], 0.25, 1e-12);
  EXPECT_NEAR(query.position[1], 0.75, 1e-12);
  query = history.At(3000);
  ASSERT_EQ(query.lookup, JointLookup::kInterpolated);
  EXPECT_NEAR(query.position[0], 2.0, 1e-12);
  EXPECT_NEAR(query.position[1], -0.5, 1e-12);
  // Exactly on a sample, the ends included.
  EXPECT_EQ(history.At(1000).position, Q(0.0, 1.0));
  EXPECT_EQ(history.At(2000).position, Q(1.0, 0.0));
  EXPECT_EQ(history.At(4000).position, Q(3.0, -1.0));
  EXPECT_EQ(history.At(4000).lookup, JointLookup::kInterpolated);
}

TEST(JointHistoryTest, OutsideTheSamples) {
  JointHistory history(2, {});
  history.Add(1000, Q(0.0, 0.0));
  // A single sample is held when extrapolating.
  JointQuery query = history.At(1500, 1000);
  ASSERT_EQ(query.lookup, JointLookup::kExtrapolated);
  EXPECT_EQ(query.position, Q(0.0, 0.0));
  history.Add(2000, Q(1.0, 2.0));
  EXPECT_EQ(history.At(999).lookup, JointLookup::kTooOld);
  EXPECT_EQ(history.At(2001).lookup, JointLookup::kNotYetCovered);
  EXPECT_EQ(history.At(3001, 1000).lookup, JointLookup::kNotYetCovered);
  query = history.At(2500, 1000);
  ASSERT_EQ(query.lookup, JointLookup::kExtrapolated);
  EXPECT_NEAR(query.position[0], 1.5, 1e-12);  // along the last two samples
  EXPECT_NEAR(query.position[1], 3.0, 1e-12);
  EXPECT_STREQ(ToString(JointLookup::kNotYetCovered), "not yet covered");
}

TEST(JointHistoryTest, RefusesOldSamplesAndForgetsBeyondTheSpan) {
  JointHistoryOptions options;
  options.span_s = 0.01;  // 10 ms
  JointHistory history(2, options);
  for (int k = 0; k <= 10; ++k) EXPECT_TRUE(history.Add(1000 * k, Q(k, k)));
  EXPECT_FALSE(history.Add(10000, Q(0.0, 0.0)));  // repeated
  EXPECT_FALSE(history.Add(5000, Q(0.0, 0.0)));   // out of order
  EXPECT_EQ(history.newest_utime(), 10000);
  EXPECT_EQ(history.oldest_utime(), 0);
  history.Add(30000, Q(30.0, 30.0));
  // Two samples at least stay, so that extrapolation has a slope.
  EXPECT_EQ(history.size(), 2);
  EXPECT_EQ(history.oldest_utime(), 10000);
  EXPECT_EQ(history.At(5000).lookup, JointLookup::kTooOld);
  history.Clear();
  EXPECT_TRUE(history.empty());
  EXPECT_THROW(history.newest_utime(), std::logic_error);
}

// q(t) = q0 + v t + a t^2 / 2, sampled at 100 Hz: the quadratic fit is exact, so the mean
// velocity over any horizon is (q(t1) - q(t0)) / (t1 - t0) = v + a (t0 + t1) / 2.
TEST(JointHistoryTest, MeanVelocityCarriesTheAccelerationAcrossTheHorizon) {
  const JointVector q0 = Q(0.1, -0.2), v = Q(0.5, -0.3), a = Q(-4.0, 2.0);
  auto q_at = [&](double t) -> JointVector { return q0 + v * t + 0.5 * a * t * t; };
  JointHistory history(2, {});
  for (int k = 0; k <= 20; ++k) history.Add(10000 * k, q_at(0.01 * k));
  const int64_t from = 195000, to = 228333;  // a frame 5 ms before the newest sample, 30 Hz
  const std::optional<JointVector> velocity = history.MeanVelocity(from, to, 50000);
  ASSERT_TRUE(velocity.has_value());
  const JointVector expected = (q_at(1e-6 * to) - q_at(1e-6 * from)) / (1e-6 * (to - from));
  EXPECT_LT((*velocity - expected).norm(), 1e-9);
  // A straight line through the window gives the rate at its middle (0.175 s), 37 ms before
  // the horizon's: that misses by |a| * 0.037 s = 0.16 rad/s.
  EXPECT_GT((expected - (v + a * 0.175)).norm(), 0.1);
}

// Samples newer than the horizon (a late frame) are not the motion across it: the window
// ends at the horizon's end. Here the joints stop at 0.3 s, after the horizon.
TEST(JointHistoryTest, MeanVelocityFitsTheSamplesNearestTheHorizon) {
  const JointVector v = Q(0.5, -0.3), a = Q(-4.0, 2.0);
  auto q_at = [&](double t) -> JointVector {
    const double s = std::min(t, 0.3);
    return v * s + 0.5 * a * s * s;
  };
  JointHistory history(2, {});
  for (int k = 0; k <= 40; ++k) history.Add(10000 * k, q_at(0.01 * k));
  const int64_t from = 195000, to = 228333;
  const std::optional<JointVector> velocity = history.MeanVelocity(from, to, 50000);
  ASSERT_TRUE(velocity.has_value());
  const JointVector expected = (q_at(1e-6 * to) - q_at(1e-6 * from)) / (1e-6 * (to - from));
  EXPECT_LT((*velocity - expected).norm(), 1e-9);
}

TEST(JointHistoryTest, MeanVelocityNeedsThreeSamplesInTheWindow) {
  JointHistory history(2, {});
  EXPECT_FALSE(history.MeanVelocity(0, 1000, 50000).has_value());  // empty
  history.Add(0, Q(0.0, 0.0));
  history.Add(10000, Q(0.1, 0.0));
  EXPECT_FALSE(history.MeanVelocity(10000, 40000, 50000).has_value());  // two samples
  history.Add(20000, Q(0.2, 0.0));
  const std::optional<JointVector> velocity = history.MeanVelocity(20000, 50000, 50000);
  ASSERT_TRUE(velocity.has_value());
  EXPECT_NEAR((*velocity)[0], 10.0, 1e-9);
  EXPECT_NEAR((*velocity)[1], 0.0, 1e-9);
  // Only the samples of the window count: 15 ms holds two of them.
  EXPECT_FALSE(history.MeanVelocity(20000, 50000, 15000).has_value());
  EXPECT_FALSE(history.MeanVelocity(20000, 20000, 50000).has_value());  // empty horizon
  EXPECT_FALSE(history.MeanVelocity(20000, 50000, 0).has_value());      // empty window
}

TEST(JointHistoryTest, InvalidInputThrows) {
  JointHistory history(2, {});
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { history.Add(0, JointVector::Zero(3)); },
      {"expected 2 finite joint positions", "received 3"});
  EXPECT_THROW(history.Add(0, Q(std::nan(""), 0.0)), std::invalid_argument);
  EXPECT_TRUE(history.empty());
  JointHistoryOptions options;
  options.span_s = 0.0;
  EXPECT_THROW(JointHistory(2, options), std::invalid_argument);
  EXPECT_THROW(JointHistory(0, {}), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
