#include "estimation/core/model_measurement.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimation/core/midpoint.h"
#include "test_support/paper_target.h"
#include "test_support/synthetic_scene.h"
#include "test_support/config_test_support.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::NumericalJacobian;
using test::PaperLayout;
using test::PaperModelVector;
using test::SyntheticScene;

constexpr double kDeg = M_PI / 180.0;

TEST(ModelOutputTest, IsEquation15) {
  const TargetLayout layout = PaperLayout();
  std::mt19937 rng(61);
  const Pose X_EO = test::RandomPose(&rng, 0.3);
  const std::vector<int> indices = {0, 1, 2, 3};
  const Eigen::VectorXd output = ModelOutput(layout, X_EO, PaperModelVector(), indices);
  ASSERT_EQ(output.size(), 12);
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(output.segment<3>(3 * k).isApprox(X_EO * test::PaperPointsO().col(k), 1e-14));
  }
}

TEST(ModelOutputJacobianTest, MatchesFiniteDifferencesOfModelOutput) {
  const TargetLayout layout = PaperLayout();
  std::mt19937 rng(62);
  for (const std::vector<int>& indices :
       {std::vector<int>{0, 1, 2, 3}, std::vector<int>{3, 1}, std::vector<int>{0, 2, 3, 4}}) {
    const Pose X_EO = test::RandomPose(&rng, 0.3);
    const Eigen::MatrixXd H = ModelOutputJacobian(layout, X_EO, indices);
    const Eigen::MatrixXd numerical = NumericalJacobian(
        [&](const Eigen::VectorXd& beta) { return ModelOutput(layout, X_EO, beta, indices); },
        PaperModelVector(), 1e-6);
    ASSERT_EQ(H.rows(), 3 * static_cast<int>(indices.size()));
    ASSERT_EQ(H.cols(), 9);
    EXPECT_LT((H - numerical).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(ModelOutputJacobianTest, UnmeasuredPointsHaveZeroColumns) {
  const TargetLayout layout = PaperLayout();
  std::mt19937 rng(63);
  const Eigen::MatrixXd H = ModelOutputJacobian(layout, test::RandomPose(&rng), {0, 3});
  // beta: X1 | X2 Y2 Z2 | X3 Y3 Z3 | X4 Y4; points 2 and 3 (indices 1, 2) not measured.
  EXPECT_EQ(H.middleCols(1, 6).norm(), 0.0);
  EXPECT_GT(H.col(0).norm(), 0.5);
  EXPECT_GT(H.col(8).norm(), 0.5);
}

class BuildModelMeasurementTest : public ::testing::Test {
 protected:
  View ViewAt(double phase, int64_t utime) const {
    return scene_.ViewFrom(scene_.OrbitX_BC(phase), utime);
  }
  bool Build(const View& previous, const View& current, double min_parallax,
             ModelMeasurement* measurement, ModelSkip* why) const {
    return BuildModelMeasurement(scene_.camera(), layout_, scene_.X_EC(), previous, current,
                                 {0.5, min_parallax}, measurement, why);
  }

  SyntheticScene scene_;
  TargetLayout layout_ = PaperLayout();
};

TEST_F(BuildModelMeasurementTest, ExactViewsGiveExactPointsAndPose) {
  const View previous = ViewAt(0.0, 1000);
  const View current = ViewAt(0.6, 2000000);
  ModelMeasurement measurement;
  ModelSkip why;
  ASSERT_TRUE(Build(previous, current, 2.0 * kDeg, &measurement, &why)) << why.reason;
  const Pose X_EO = scene_.X_EO(current);
  EXPECT_LT((measurement.X_EO.matrix() - X_EO.matrix()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(measurement.point_indices, (std::vector<int>{0, 1, 2, 3}));  // not the origin
  ASSERT_EQ(measurement.p_E.size(), 12);
  for (int k = 0; k < 4; ++k) {
    const Vector3 p_E = X_EO * scene_.points_O().col(measurement.point_indices[k]);
    EXPECT_LT((measurement.p_E.segment<3>(3 * k) - p_E).norm(), 1e-9) << "point " << k;
  }
  // The decoupled output equation is then satisfied by the true model.
  EXPECT_LT((ModelOutput(layout_, measurement.X_EO, PaperModelVector(),
                         measurement.point_indices) -
             measurement.p_E)
                .cwiseAbs()
                .maxCoeff(),
            1e-9);
  EXPECT_GT(measurement.min_parallax, 5.0 * kDeg);
  EXPECT_LT(measurement.max_gap, 1e-10);
}

TEST_F(BuildModelMeasurementTest, ResidualCovarianceMatchesMonteCarlo) {
  // The residual P^Ek - F(W_EO, beta_O) at the true model, with W_EO from the same noisy
  // triangulated points (eq. 8), against ModelResidualCovariance.
  const double sigma = 0.5;
  const View previous = ViewAt(0.0, 1);
  const View current = ViewAt(0.6, 2);
  ModelMeasurement exact;
  ModelSkip why;
  ASSERT_TRUE(BuildModelMeasurement(scene_.camera(), layout_, scene_.X_EC(), previous, current,
                                    {sigma, 0.0}, &exact, &why))
      << why.reason;
  const Eigen::MatrixXd predicted = ModelResidualCovariance(layout_, exact, PaperModelVector());
  ASSERT_EQ(predicted.rows(), 12);
  std::mt19937 rng(64);
  std::normal_distribution<double> noise(0.0, sigma);
  const int n = 2000;
  Eigen::MatrixXd residuals(12, n);
  for (int i = 0; i < n; ++i) {
    View noisy_previous = previous, noisy_current = current;
    for (int k = 0; k < noisy_previous.uv_px.size(); ++k) {
      noisy_previous.uv_px.data()[k] += noise(rng);
      noisy_current.uv_px.data()[k] += noise(rng);
    }
    ModelMeasurement measurement;
    ASSERT_TRUE(BuildModelMeasurement(scene_.camera(), layout_, scene_.X_EC(), noisy_previous,
                                      noisy_current, {sigma, 0.0}, &measurement, &why))
        << why.reason;
    residuals.col(i) = measurement.p_E - ModelOutput(layout_, measurement.X_EO,
                                                     PaperModelVector(),
                                                     measurement.point_indices);
  }
  const Eigen::VectorXd mean = residuals.rowwise().mean();
  const Eigen::MatrixXd centred = residuals.colwise() - mean;
  const Eigen::MatrixXd sample = centred * centred.transpose() / (n - 1);
  EXPECT_LT((sample - predicted).norm(), 0.15 * predicted.norm())
      << "sample\n" << sample << "\npredicted\n" << predicted;
  for (int k = 0; k < 4; ++k) {
    const double sample_trace = sample.block<3, 3>(3 * k, 3 * k).trace();
    const double predicted_trace = predicted.block<3, 3>(3 * k, 3 * k).trace();
    EXPECT_NEAR(sample_trace / predicted_trace, 1.0, 0.15) << "point " << k;
  }
  // The frame noise matters: the points' own covariance alone is far smaller for point 3.
  const double point_only_trace = exact.covariance.block<3, 3>(6, 6).trace();
  const double residual_trace = predicted.block<3, 3>(6, 6).trace();
  EXPECT_GT(residual_trace, 1.5 * point_only_trace);
}

TEST_F(BuildModelMeasurementTest, CovarianceIsBlockDiagonalFromThePixelNoise) {
  const View previous = ViewAt(0.0, 1);
  const View current = ViewAt(0.6, 2);
  ModelMeasurement measurement;
  ModelSkip why;
  ASSERT_TRUE(Build(previous, current, 2.0 * kDeg, &measurement, &why)) << why.reason;
  ASSERT_EQ(measurement.covariance.rows(), 12);
  ASSERT_EQ(measurement.covariance.cols(), 12);
  const Pose X_EkC_previous = current.X_BE.inverse() * previous.X_BE * scene_.X_EC();
  for (int a = 0; a < 4; ++a) {
    const int j = measurement.point_indices[a];
    const TriangulatedPoint point =
        TriangulateMidpoint(scene_.camera(), X_EkC_previous, previous.uv_px.col(j),
                            scene_.X_EC(), current.uv_px.col(j), 0.5);
    EXPECT_LT((measurement.covariance.block<3, 3>(3 * a, 3 * a) - point.covariance).norm(),
              1e-12 * point.covariance.norm());
    for (int b = 0; b < 4; ++b) {
      if (b != a) {
        EXPECT_EQ((measurement.covariance.block<3, 3>(3 * a, 3 * b).norm()), 0.0);
      }
    }
  }
}

TEST_F(BuildModelMeasurementTest, NoisyPixelsLeaveAGapBetweenTheRays) {
  View previous = ViewAt(0.0, 1);
  const View current = ViewAt(0.6, 2);
  previous.uv_px(1, 2) += 2.0;
  ModelMeasurement measurement;
  ModelSkip why;
  ASSERT_TRUE(Build(previous, current, 2.0 * kDeg, &measurement, &why)) << why.reason;
  EXPECT_GT(measurement.max_gap, 1e-5);
}

TEST_F(BuildModelMeasurementTest, SmallParallaxFailsWithAReason) {
  const View previous = ViewAt(0.0, 1);
  const View current = ViewAt(0.005, 2);  // 0.4 mm of camera motion
  ModelMeasurement measurement;
  ModelSkip why;
  EXPECT_FALSE(Build(previous, current, 2.0 * kDeg, &measurement, &why));
  EXPECT_NE(why.reason.find("parallax"), std::string::npos) << why.reason;
  EXPECT_NE(why.reason.find("below the threshold"), std::string::npos) << why.reason;
}

TEST_F(BuildModelMeasurementTest, IdenticalViewsFailWithoutThrowing) {
  const View view = ViewAt(0.0, 1);
  ModelMeasurement measurement;
  ModelSkip why;
  EXPECT_FALSE(Build(view, view, 0.0, &measurement, &why));
  EXPECT_EQ(why.kind, ModelSkipKind::kLowParallax);
  EXPECT_NE(why.reason.find("parallax 0.00 deg"), std::string::npos) << why.reason;
}

TEST_F(BuildModelMeasurementTest, MissingFrameFeatureFails) {
  for (const int missing_label : {5, 1, 4}) {
    const View previous = ViewAt(0.0, 1);
    View current = ViewAt(0.6, 2);
    current.found[layout_.IndexOfLabel(missing_label)] = false;
    ModelMeasurement measurement;
    ModelSkip why;
    EXPECT_FALSE(Build(previous, current, 2.0 * kDeg, &measurement, &why));
    EXPECT_NE(why.reason.find("frame feature " + std::to_string(missing_label) + " missing"),
              std::string::npos)
        << why.reason;
  }
  // NaN pixels count as missing.
  View previous = ViewAt(0.0, 1);
  previous.uv_px.col(layout_.origin_index()).setConstant(std::nan(""));
  ModelMeasurement measurement;
  ModelSkip why;
  EXPECT_FALSE(Build(previous, ViewAt(0.6, 2), 2.0 * kDeg, &measurement, &why));
}

TEST_F(BuildModelMeasurementTest, MissingNonFrameFeatureIsLeftOut) {
  View previous = ViewAt(0.0, 1);
  const View current = ViewAt(0.6, 2);
  previous.found[1] = false;  // feature 2
  ModelMeasurement measurement;
  ModelSkip why;
  ASSERT_TRUE(Build(previous, current, 2.0 * kDeg, &measurement, &why)) << why.reason;
  EXPECT_EQ(measurement.point_indices, (std::vector<int>{0, 2, 3}));
  EXPECT_EQ(measurement.p_E.size(), 9);
  EXPECT_LT((measurement.X_EO.matrix() - scene_.X_EO(current).matrix()).cwiseAbs().maxCoeff(),
            1e-9);
}

TEST_F(BuildModelMeasurementTest, SkipsSayTheirKind) {
  ModelMeasurement measurement;
  ModelSkip why;
  const View previous = ViewAt(0.0, 1);
  View current = ViewAt(0.6, 2);
  EXPECT_FALSE(Build(previous, ViewAt(0.005, 2), 2.0 * kDeg, &measurement, &why));
  EXPECT_EQ(why.kind, ModelSkipKind::kLowParallax);
  // Identical views: the rays coincide, which is no parallax either.
  EXPECT_FALSE(Build(previous, previous, 0.0, &measurement, &why));
  EXPECT_EQ(why.kind, ModelSkipKind::kLowParallax) << why.reason;
  current.found[layout_.IndexOfLabel(1)] = false;
  EXPECT_FALSE(Build(previous, current, 2.0 * kDeg, &measurement, &why));
  EXPECT_EQ(why.kind, ModelSkipKind::kFeatureMissing);
  EXPECT_TRUE(test::Contains(why.reason, "eq. 8 needs origin 5, axis 1 and plane 4")) << why.reason;
  EXPECT_STREQ(ToString(ModelSkipKind::kFeatureMissing), "feature missing");
}

TEST_F(BuildModelMeasurementTest, WithoutTheFrameRuleAPairMeasuresWhatBothViewsHold) {
  // estimate_target_pose measures the points in B, so no eq. (8) frame is needed: a pair
  // missing frame features still measures the rest, exactly (noise-free views).
  View previous = ViewAt(0.0, 1);
  View current = ViewAt(0.6, 2);
  previous.found[layout_.IndexOfLabel(5)] = false;  // the origin feature
  current.found[layout_.IndexOfLabel(1)] = false;   // and the axis feature
  ModelPairOptions options{0.5, 2.0 * kDeg, /*require_frame_features=*/false};
  ModelMeasurement measurement;
  ModelSkip why;
  ASSERT_TRUE(BuildModelMeasurement(scene_.camera(), layout_, scene_.X_EC(), previous, current,
                                    options, &measurement, &why))
      << why.reason;
  EXPECT_FALSE(measurement.has_frame);
  EXPECT_EQ(measurement.triangulated,
            (std::vector<bool>{false, true, true, true, false}));  // labels 1 2 3 4 5
  const Pose X_EO = scene_.X_EO(current);
  for (const int j : {1, 2, 3}) {
    EXPECT_LT((measurement.points_E.col(j) - X_EO * Vector3(scene_.points_O().col(j))).norm(),
              1e-9)
        << "feature " << j;
  }
  // No feature in both views: nothing to measure, said as a missing feature.
  for (int j = 0; j < 5; ++j) current.found[j] = (j == 0);
  for (int j = 0; j < 5; ++j) previous.found[j] = (j != 0);
  EXPECT_FALSE(BuildModelMeasurement(scene_.camera(), layout_, scene_.X_EC(), previous, current,
                                     options, &measurement, &why));
  EXPECT_EQ(why.kind, ModelSkipKind::kFeatureMissing);
  EXPECT_EQ(why.reason, "no feature in both views");
}

TEST_F(BuildModelMeasurementTest, WrongViewSizesThrow) {
  View previous = ViewAt(0.0, 1);
  const View current = ViewAt(0.6, 2);
  previous.found.pop_back();
  ModelMeasurement measurement;
  ModelSkip why;
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { Build(previous, current, 2.0 * kDeg, &measurement, &why); },
      {"expected 5 features per view", "4 flags"});
}

}  // namespace
}  // namespace pbvs
