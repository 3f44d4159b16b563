#include "estimation/core/midpoint.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_support/look_at.h"
#include "test_support/paper_target.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ExpectThrowWithMessage;
using test::LookAt;
using test::NumericalJacobian;
using test::TestCamera;

// Two cameras 8 cm apart, both looking at a point 0.3 m in front of them.
struct TwoViews {
  Pose X_AC1, X_AC2;
  Vector3 p_A;
};
TwoViews MakeTwoViews() {
  TwoViews views;
  views.p_A = Vector3(0.01, -0.02, 0.0);
  views.X_AC1 = LookAt(Vector3(-0.04, 0.01, 0.3), Vector3::Zero());
  views.X_AC2 = LookAt(Vector3(0.04, -0.01, 0.29), Vector3(0.005, 0.0, 0.0));
  return views;
}

Vector2 Pixel(const PinholeCamera& camera, const Pose& X_AC, const Vector3& p_A) {
  return camera.Project(X_AC.inverse() * p_A);
}

TEST(MidpointOfRaysTest, IntersectingRaysMeetAtTheirIntersection) {
  const Vector3 p(0.3, -0.2, 1.5);
  const Vector3 o1(0, 0, 0), o2(0.5, 0.1, 0.0);
  const RayPairMidpoint m = MidpointOfRays(o1, 2.0 * (p - o1), o2, 0.5 * (p - o2));
  EXPECT_LT((m.p_A - p).norm(), 1e-14);
  EXPECT_NEAR(m.t1, 0.5, 1e-14);
  EXPECT_NEAR(m.t2, 2.0, 1e-14);
  EXPECT_NEAR(m.gap, 0.0, 1e-14);
  const double expected_parallax = std::acos((p - o1).normalized().dot((p - o2).normalized()));
  EXPECT_NEAR(m.parallax, expected_parallax, 1e-12);
}

TEST(MidpointOfRaysTest, SkewRaysGiveTheMidpointOfTheCommonPerpendicular) {
  // Ray 1 along x at z = 0, ray 2 along y at z = 1 (through x = 2): the common
  // perpendicular joins (2, 0, 0) and (2, 0, 1).
  const RayPairMidpoint m = MidpointOfRays(Vector3(-1, 0, 0), Vector3(1, 0, 0),
                                           Vector3(2, -3, 1), Vector3(0, 1, 0));
  EXPECT_LT((m.p_A - Vector3(2, 0, 0.5)).norm(), 1e-14);
  EXPECT_NEAR(m.t1, 3.0, 1e-14);
  EXPECT_NEAR(m.t2, 3.0, 1e-14);
  EXPECT_NEAR(m.gap, 1.0, 1e-14);
  EXPECT_NEAR(m.parallax, M_PI / 2, 1e-14);
}

TEST(MidpointOfRaysTest, DirectionJacobiansMatchFiniteDifferences) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector3 o1(noise(rng), noise(rng), noise(rng));
    const Vector3 o2 = Vector3(0.2, 0.05, 0.0) + Vector3(noise(rng), noise(rng), noise(rng));
    const Vector3 p(0.1, 0.0, 1.0);
    // Skew rays: perturb the exact directions.
    const Vector3 d1 = p - o1 + Vector3(noise(rng), noise(rng), noise(rng));
    const Vector3 d2 = 0.7 * (p - o2) + Vector3(noise(rng), noise(rng), noise(rng));
    const RayPairMidpoint m = MidpointOfRays(o1, d1, o2, d2);
    ASSERT_GT(m.gap, 1e-4);  // the test must exercise the skew case
    const Eigen::MatrixXd numerical1 = NumericalJacobian(
        [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
          return MidpointOfRays(o1, d, o2, d2).p_A;
        },
        d1, 1e-7);
    const Eigen::MatrixXd numerical2 = NumericalJacobian(
        [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
          return MidpointOfRays(o1, d1, o2, d).p_A;
        },
        d2, 1e-7);
    EXPECT_LT((Eigen::MatrixXd(m.dp_dd1) - numerical1).norm(), 1e-6 * numerical1.norm());
    EXPECT_LT((Eigen::MatrixXd(m.dp_dd2) - numerical2).norm(), 1e-6 * numerical2.norm());
  }
}

TEST(MidpointOfRaysTest, ParallelRaysThrowDomainError) {
  ExpectThrowWithMessage<std::domain_error>(
      [] { MidpointOfRays(Vector3(0, 0, 0), Vector3(0, 0, 1), Vector3(0.1, 0, 0),
                          Vector3(0, 0, 2)); },
      {"expected two non-parallel rays"});
  // Anti-parallel and nearly parallel too.
  EXPECT_THROW(MidpointOfRays(Vector3(0, 0, 0), Vector3(0, 0, 1), Vector3(0.1, 0, 0),
                              Vector3(0, 0, -1)),
               std::domain_error);
  EXPECT_THROW(MidpointOfRays(Vector3(0, 0, 0), Vector3(0, 0, 1), Vector3(0.1, 0, 0),
                              Vector3(1e-9, 0, 1)),
               std::domain_error);
}

TEST(MidpointOfRaysTest, ZeroDirectionThrowsDomainError) {
  EXPECT_THROW(MidpointOfRays(Vector3(0, 0, 0), Vector3::Zero(), Vector3(0.1, 0, 0),
                              Vector3(0, 0, 1)),
               std::domain_error);
}

TEST(MidpointOfRaysTest, PointBehindARayOriginThrowsDomainError) {
  // The rays meet at (0, 0, -1), behind both origins.
  ExpectThrowWithMessage<std::domain_error>(
      [] { MidpointOfRays(Vector3(0, 0, 0), Vector3(0, 0, 1), Vector3(1, 0, 0),
                          Vector3(1, 0, 1)); },
      {"in front of both cameras"});
  // In front of one camera only.
  EXPECT_THROW(MidpointOfRays(Vector3(0, 0, 0), Vector3(0, 0, 1), Vector3(1, 0, 2),
                              Vector3(1, 0, 1)),
               std::domain_error);
}

TEST(TriangulateMidpointTest, RecoversAPointFromTwoExactViews) {
  const PinholeCamera camera = TestCamera();
  const TwoViews views = MakeTwoViews();
  std::mt19937 rng(32);
  std::uniform_real_distribution<double> offset(-0.05, 0.05);
  for (int i = 0; i < 50; ++i) {
    const Vector3 p_A = views.p_A + Vector3(offset(rng), offset(rng), offset(rng));
    const TriangulatedPoint point =
        TriangulateMidpoint(camera, views.X_AC1, Pixel(camera, views.X_AC1, p_A), views.X_AC2,
                            Pixel(camera, views.X_AC2, p_A), 0.5);
    EXPECT_LT((point.p_A - p_A).norm(), 1e-9);
    EXPECT_GT(point.parallax, 0.2);
  }
}

TEST(TriangulateMidpointTest, ResultIsInTheFrameOfTheCameraPoses) {
  // Eq. (4)-(6): the same pair in the frame of camera 2 gives X_C2A * p_A.
  const PinholeCamera camera = TestCamera();
  const TwoViews views = MakeTwoViews();
  const Vector2 uv1 = Pixel(camera, views.X_AC1, views.p_A);
  const Vector2 uv2 = Pixel(camera, views.X_AC2, views.p_A);
  const Pose X_C2A = views.X_AC2.inverse();
  const TriangulatedPoint point =
      TriangulateMidpoint(camera, X_C2A * views.X_AC1, uv1, Pose::Identity(), uv2, 0.5);
  EXPECT_LT((point.p_A - X_C2A * views.p_A).norm(), 1e-9);
}

TEST(TriangulateMidpointTest, PixelJacobianMatchesFiniteDifferences) {
  const PinholeCamera camera = TestCamera();
  const TwoViews views = MakeTwoViews();
  // Slightly inconsistent pixels, so that the rays are skew.
  const Vector2 uv1 = Pixel(camera, views.X_AC1, views.p_A) + Vector2(0.7, -0.4);
  const Vector2 uv2 = Pixel(camera, views.X_AC2, views.p_A) + Vector2(-0.3, 0.9);
  Eigen::VectorXd pixels(4);
  pixels << uv1, uv2;
  const Eigen::MatrixXd numerical = NumericalJacobian(
      [&](const Eigen::VectorXd& s) -> Eigen::VectorXd {
        return TriangulateMidpoint(camera, views.X_AC1, s.head<2>(), views.X_AC2, s.tail<2>(),
                                   1.0)
            .p_A;
      },
      pixels, 1e-3);
  const Eigen::MatrixXd analytic =
      TriangulationPixelJacobian(camera, views.X_AC1, uv1, views.X_AC2, uv2);
  EXPECT_LT((analytic - numerical).norm(), 1e-7 * numerical.norm())
      << "analytic\n" << analytic << "\nnumerical\n" << numerical;
}

TEST(TriangulateMidpointTest, CovarianceIsSigmaSquaredJJt) {
  const PinholeCamera camera = TestCamera();
  const TwoViews views = MakeTwoViews();
  const Vector2 uv1 = Pixel(camera, views.X_AC1, views.p_A);
  const Vector2 uv2 = Pixel(camera, views.X_AC2, views.p_A);
  const Eigen::Matrix<double, 3, 4> J =
      TriangulationPixelJacobian(camera, views.X_AC1, uv1, views.X_AC2, uv2);
  const TriangulatedPoint point =
      TriangulateMidpoint(camera, views.X_AC1, uv1, views.X_AC2, uv2, 0.7);
  const Matrix3 expected = 0.49 * J * J.transpose();
  EXPECT_LT((point.covariance - expected).norm(), 1e-12 * expected.norm());
  EXPECT_LT((point.covariance - point.covariance.transpose()).norm(), 1e-20);
  EXPECT_GT(point.covariance.determinant(), 0.0);
}

TEST(MidpointCovarianceAtTest, AtTheTruePointIsTheCovarianceOfItsExactImages) {
  const PinholeCamera camera = TestCamera();
  const TwoViews views = MakeTwoViews();
  const TriangulatedPoint exact = TriangulateMidpoint(
      camera, views.X_AC1, Pixel(camera, views.X_AC1, views.p_A), views.X_AC2,
      Pixel(camera, views.X_AC2, views.p_A), 0.7);
  const Matrix3 at = MidpointCovarianceAt(camera, views.X_AC1, views.X_AC2, views.p_A, 0.7);
  EXPECT_LT((at - exact.covariance).norm(), 1e-9 * exact.covariance.norm());
  // Nearer the cameras, less depth variance (the dependence the weights must not pick up
  // from a pair's own noise).
  const Vector3 nearer = views.p_A + 0.05 * (views.X_AC1.translation() - views.p_A).normalized();
  EXPECT_LT(MidpointCovarianceAt(camera, views.X_AC1, views.X_AC2, nearer, 0.7).trace(),
            at.trace());
}

TEST(MidpointCovarianceAtTest, APointBehindACameraThrowsDomainError) {
  const PinholeCamera camera = TestCamera();
  const TwoViews views = MakeTwoViews();
  const Vector3 behind = views.X_AC1 * Vector3(0.0, 0.0, -0.2);
  ExpectThrowWithMessage<std::domain_error>(
      [&] { MidpointCovarianceAt(camera, views.X_AC1, views.X_AC2, behind, 0.5); },
      {"expected the point in front of both cameras", "received depths -0.2"});
}

// Why the model EKF evaluates R_k at its estimate (model_ekf.h, noise_at_estimate): fusing
// many noisy midpoints of one point with each weighted by the inverse of its covariance at
// its own noisy position biases the fused point (a point triangulated too near is trusted
// more), by many of the fused estimate's std; with the covariance at a point that does not
// carry the pair's noise (here the truth) the fused point is consistent.
TEST(MidpointCovarianceAtTest, WeightsAtTheNoisyMidpointsBiasTheFusedPoint) {
  const PinholeCamera camera = TestCamera();
  const TwoViews views = MakeTwoViews();
  const Vector2 uv1 = Pixel(camera, views.X_AC1, views.p_A);
  const Vector2 uv2 = Pixel(camera, views.X_AC2, views.p_A);
  const double sigma = 2.0;
  const Matrix3 W_true =
      MidpointCovarianceAt(camera, views.X_AC1, views.X_AC2, views.p_A, sigma).inverse();
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, sigma);
  Matrix3 info_noisy = Matrix3::Zero(), info_true = Matrix3::Zero();
  Vector3 sum_noisy = Vector3::Zero(), sum_true = Vector3::Zero();
  for (int i = 0; i < 20000; ++i) {
    const TriangulatedPoint z =
        TriangulateMidpoint(camera, views.X_AC1, uv1 + Vector2(noise(rng), noise(rng)),
                            views.X_AC2, uv2 + Vector2(noise(rng), noise(rng)), sigma);
    const Matrix3 W_noisy = z.covariance.inverse();
    info_noisy += W_noisy;
    sum_noisy += W_noisy * z.p_A;
    info_true += W_true;
    sum_true += W_true * z.p_A;
  }
  const auto chi2 = [&](const Matrix3& info, const Vector3& sum) {
    const Vector3 e = info.inverse() * sum - views.p_A;
    return e.dot(info * e);
  };
  const double biased = chi2(info_noisy, sum_noisy), consistent = chi2(info_true, sum_true);
  RecordProperty("chi2_weights_at_noisy_midpoints", std::to_string(biased));
  RecordProperty("chi2_weights_at_truth", std::to_string(consistent));
  EXPECT_GT(biased, 16.27) << "chi-square(3) at 0.999";
  EXPECT_LT(consistent, 16.27);
}

TEST(TriangulateMidpointTest, PropagatedCovarianceMatchesMonteCarlo) {
  const PinholeCamera camera = TestCamera();
  const TwoViews views = MakeTwoViews();
  const Vector2 uv1 = Pixel(camera, views.X_AC1, views.p_A);
  const Vector2 uv2 = Pixel(camera, views.X_AC2, views.p_A);
  const double sigma = 0.5;
  const Matrix3 propagated =
      TriangulateMidpoint(camera, views.X_AC1, uv1, views.X_AC2, uv2, sigma).covariance;
  std::mt19937 rng(33);
  std::normal_distribution<double> noise(0.0, sigma);
  const int n = 2000;
  Eigen::Matrix3Xd samples(3, n);
  for (int i = 0; i < n; ++i) {
    const Vector2 noisy1 = uv1 + Vector2(noise(rng), noise(rng));
    const Vector2 noisy2 = uv2 + Vector2(noise(rng), noise(rng));
    samples.col(i) =
        TriangulateMidpoint(camera, views.X_AC1, noisy1, views.X_AC2, noisy2, sigma).p_A;
  }
  const Vector3 mean = samples.rowwise().mean();
  const Eigen::Matrix3Xd centred = samples.colwise() - mean;
  const Matrix3 sample_covariance = centred * centred.transpose() / (n - 1);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(sample_covariance(i, i) / propagated(i, i), 1.0, 0.15)
        << "sample\n" << sample_covariance << "\npropagated\n" << propagated;
  }
  // Bias well below the spread.
  EXPECT_LT((mean - views.p_A).norm(), 0.2 * std::sqrt(propagated.trace()));
}

TEST(TriangulateMidpointTest, BadInputThrows) {
  const PinholeCamera camera = TestCamera();
  const TwoViews views = MakeTwoViews();
  const Vector2 uv1 = Pixel(camera, views.X_AC1, views.p_A);
  const Vector2 uv2 = Pixel(camera, views.X_AC2, views.p_A);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { TriangulateMidpoint(camera, views.X_AC1, Vector2(nan, 1.0), views.X_AC2, uv2, 1.0); },
      {"expected finite pixel coordinates"});
  EXPECT_THROW(TriangulationPixelJacobian(camera, views.X_AC1, uv1, views.X_AC2,
                                          Vector2(1.0, nan)),
               std::invalid_argument);
  // The same camera pose twice: the rays through one pixel are the same ray.
  EXPECT_THROW(TriangulateMidpoint(camera, views.X_AC1, uv1, views.X_AC1, uv1, 1.0),
               std::domain_error);
  // Camera 2 turned around: its ray for the pixel points away from the point.
  const Pose X_AC2_flipped =
      views.X_AC2 * MakePose(Vector3(1, -1, -1).asDiagonal().toDenseMatrix(), Vector3::Zero());
  EXPECT_THROW(TriangulateMidpoint(camera, views.X_AC1, uv1, X_AC2_flipped, uv2, 1.0),
               std::domain_error);
}

}  // namespace
}  // namespace pbvs
