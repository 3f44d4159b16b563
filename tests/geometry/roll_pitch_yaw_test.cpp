#include "geometry/roll_pitch_yaw.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace pbvs {
namespace {

Matrix3 ElementaryRotation(const Vector3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

TEST(RotationFromRpyTest, ComposesZyxInThePapersOrder) {
  const Vector3 rpy(0.3, -0.7, 1.1);
  const Matrix3 expected = ElementaryRotation(Vector3::UnitZ(), 0.3) *
                           ElementaryRotation(Vector3::UnitY(), -0.7) *
                           ElementaryRotation(Vector3::UnitX(), 1.1);
  EXPECT_TRUE(RotationFromRpy(rpy).isApprox(expected, 1e-14));
}

TEST(RotationFromRpyTest, SingleAnglesAreElementaryRotations) {
  EXPECT_TRUE(RotationFromRpy(Vector3(0.5, 0, 0))
                  .isApprox(ElementaryRotation(Vector3::UnitZ(), 0.5), 1e-15));
  EXPECT_TRUE(RotationFromRpy(Vector3(0, 0.5, 0))
                  .isApprox(ElementaryRotation(Vector3::UnitY(), 0.5), 1e-15));
  EXPECT_TRUE(RotationFromRpy(Vector3(0, 0, 0.5))
                  .isApprox(ElementaryRotation(Vector3::UnitX(), 0.5), 1e-15));
}

TEST(RpyFromRotationTest, RoundTripsRandomAnglesAwayFromGimbalLock) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> yaw_roll(-M_PI + 1e-9, M_PI - 1e-9);
  std::uniform_real_distribution<double> pitch(-M_PI / 2 + 1e-3, M_PI / 2 - 1e-3);
  for (int i = 0; i < 1000; ++i) {
    const Vector3 rpy(yaw_roll(rng), pitch(rng), yaw_roll(rng));
    const Vector3 recovered = RpyFromRotation(RotationFromRpy(rpy));
    EXPECT_NEAR(recovered[0], rpy[0], 1e-10) << "rpy = " << rpy.transpose();
    EXPECT_NEAR(recovered[1], rpy[1], 1e-10) << "rpy = " << rpy.transpose();
    EXPECT_NEAR(recovered[2], rpy[2], 1e-10) << "rpy = " << rpy.transpose();
  }
}

TEST(RpyFromRotationTest, PitchStaysWithinHalfPi) {
  // theta = 2 is outside [-pi/2, pi/2]: the same rotation has another rpy with |theta| <=
  // pi/2, and that is the one returned.
  const Matrix3 R = RotationFromRpy(Vector3(0.4, 2.0, -0.3));
  const Vector3 rpy = RpyFromRotation(R);
  EXPECT_LE(std::abs(rpy[1]), M_PI / 2);
  EXPECT_NEAR(rpy[1], M_PI - 2.0, 1e-12);
  EXPECT_TRUE(RotationFromRpy(rpy).isApprox(R, 1e-12));
}

TEST(RpyFromRotationTest, ReproducesTheRotationAtAndNearGimbalLock) {
  // Rotations built by other arithmetic than RotationFromRpy (Eigen's angle-axis products and
  // a 1e-15 rad wobble) so that R(0,0), R(1,0) carry absolute rounding errors near the lock.
  // Within 1e-12 of the lock phi is forced to 0, which costs up to ~2e-12 in R.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), unit(-1.0, 1.0);
  for (const double sign : {1.0, -1.0}) {
    for (const double offset : {0.0, 1e-15, 1e-13, 1e-12, 1e-11, 1e-9, 1e-7, 1e-5}) {
      for (int i = 0; i < 200; ++i) {
        const Vector3 rpy(angle(rng), sign * (M_PI / 2 - offset), angle(rng));
        const Vector3 wobble(unit(rng), unit(rng), unit(rng));
        const Matrix3 R = ElementaryRotation(Vector3::UnitZ(), rpy[0]) *
                          ElementaryRotation(Vector3::UnitY(), rpy[1]) *
                          ElementaryRotation(Vector3::UnitX(), rpy[2]) *
                          ElementaryRotation(wobble.normalized(), 1e-15 * wobble.norm());
        const Vector3 recovered = RpyFromRotation(R);
        EXPECT_LE(std::abs(recovered[1]), M_PI / 2);
        EXPECT_NEAR(recovered[1], rpy[1], 1e-7);
        EXPECT_LT((RotationFromRpy(recovered) - R).norm(), 1e-11)
            << "rpy = " << rpy.transpose() << ", offset " << offset
            << ", recovered = " << recovered.transpose();
      }
    }
  }
}

TEST(RpyFromRotationTest, ExactGimbalLockPutsTheCommonRotationIntoPsi) {
  const Vector3 rpy(0.0, M_PI / 2, 0.8);
  const Vector3 recovered = RpyFromRotation(RotationFromRpy(rpy));
  EXPECT_EQ(recovered[0], 0.0);
  EXPECT_NEAR(recovered[1], M_PI / 2, 1e-12);
  EXPECT_NEAR(recovered[2], 0.8, 1e-12);
}

TEST(RotationRpyDerivativesTest, MatchCentralFiniteDifferences) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const Vector3 rpy(angle(rng), 0.5 * angle(rng), angle(rng));
    const std::array<Matrix3, 3> dR = RotationRpyDerivatives(rpy);
    for (int i = 0; i < 3; ++i) {
      Vector3 plus = rpy, minus = rpy;
      plus[i] += h;
      minus[i] -= h;
      const Matrix3 numerical = (RotationFromRpy(plus) - RotationFromRpy(minus)) / (2 * h);
      EXPECT_LT((dR[i] - numerical).norm(), 1e-8) << "angle " << i << " at " << rpy.transpose();
    }
  }
}

TEST(RotationRpyDerivativesTest, AreNonZeroAndDistinct) {
  // Guards against a derivative that is silently zero or duplicated.
  const std::array<Matrix3, 3> dR = RotationRpyDerivatives(Vector3(0.2, 0.3, 0.4));
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(dR[i].norm(), 0.5);
    for (int j = i + 1; j < 3; ++j) EXPECT_GT((dR[i] - dR[j]).norm(), 0.1);
  }
}

TEST(WrapAngleTest, MapsIntoMinusPiToPi) {
  EXPECT_DOUBLE_EQ(WrapAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(WrapAngle(1.0), 1.0);
  EXPECT_DOUBLE_EQ(WrapAngle(-1.0), -1.0);
  EXPECT_NEAR(WrapAngle(3 * M_PI / 2), -M_PI / 2, 1e-15);
  EXPECT_NEAR(WrapAngle(-3 * M_PI / 2), M_PI / 2, 1e-15);
  EXPECT_NEAR(WrapAngle(2 * M_PI + 0.25), 0.25, 1e-15);
  EXPECT_NEAR(WrapAngle(-20 * M_PI + 0.25), 0.25, 1e-13);
  EXPECT_NEAR(WrapAngle(101.0), 101.0 - 32 * M_PI, 1e-12);
  // The interval is half open: pi maps to -pi, -pi stays.
  EXPECT_DOUBLE_EQ(WrapAngle(M_PI), -M_PI);
  EXPECT_DOUBLE_EQ(WrapAngle(-M_PI), -M_PI);
}

TEST(WrapAngleTest, PreservesTheAngleModuloTwoPi) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-50.0, 50.0);
  for (int i = 0; i < 1000; ++i) {
    const double a = angle(rng);
    const double wrapped = WrapAngle(a);
    EXPECT_GE(wrapped, -M_PI);
    EXPECT_LT(wrapped, M_PI);
    EXPECT_NEAR(std::cos(wrapped), std::cos(a), 1e-12);
    EXPECT_NEAR(std::sin(wrapped), std::sin(a), 1e-12);
  }
}

}  // namespace
}  // namespace pbvs
