#include "estimation/core/pose_ekf.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "geometry/roll_pitch_yaw.h"
#include "test_support/paper_target.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ExpectThrowWithMessage;
using test::PaperPointsO;
using test::ProjectPoints;
using test::TestCamera;
using test::TestX_EC;

constexpr double kDt = 1.0 / 30.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Constant-velocity truth in pose-vector space, the filter's own model: the target starts
// 0.25 m in front of the camera and drifts and turns slowly.
class ConstantVelocityTruth {
 public:
  ConstantVelocityTruth() {
    const Pose X_CO = MakePose(RotationFromRpy(Vector3(0.3, -0.2, 0.1)),
                               Vector3(0.01, -0.015, 0.25));
    W0_ = PoseVectorFromPose(TestX_EC() * X_CO);
    W_dot_ << 0.01, -0.005, 0.008, 0.05, -0.03, 0.04;
  }
  PoseVector W(int k) const { return W0_ + k * kDt * W_dot_; }
  const PoseVector& W_dot() const { return W_dot_; }
  Eigen::Matrix2Xd Pixels(int k) const {
    return ProjectPoints(TestCamera(), TestX_EC().inverse() * PoseFromVector(W(k)),
                         PaperPointsO());
  }

 private:
  PoseVector W0_, W_dot_;
};

PoseVector Perturbed(const PoseVector& W) {
  PoseVector perturbed = W;
  const double five_deg = 5.0 * M_PI / 180.0;
  perturbed.head<3>() += Vector3(0.01, -0.01, 0.01) / std::sqrt(3.0);  // 1 cm
  perturbed.tail<3>() += Vector3(five_deg, -five_deg, five_deg);
  return perturbed;
}

double PositionError(const PoseVector& a, const PoseVector& b) {
  return (a.head<3>() - b.head<3>()).norm();
}
double AngleError(const PoseVector& a, const PoseVector& b) {
  return RotationAngleBetween(PoseFromVector(a).linear(), PoseFromVector(b).linear());
}

// Runs the filter from a perturbed start for `frames` frames of exact pixels.
PoseEkf ConvergedFilter(const ConstantVelocityTruth& truth, int frames,
                        const PoseEkfOptions& options = {}) {
  PoseEkf ekf(TestCamera(), TestX_EC(), options);
  ekf.Initialize(Perturbed(truth.W(0)));
  const std::vector<bool> found = test::AllFound(5);
  EXPECT_TRUE(ekf.Update(truth.Pixels(0), found, PaperPointsO()).updated);
  for (int k = 1; k < frames; ++k) {
    ekf.Predict(kDt);
    EXPECT_TRUE(ekf.Update(truth.Pixels(k), found, PaperPointsO()).updated);
  }
  return ekf;
}

TEST(PoseEkfTest, ConvergesToTheTruthFromAPerturbedStartWithExactPixels) {
  const ConstantVelocityTruth truth;
  // Exact pixels of the filter's own motion model: the error falls to rounding level
  // (~1e-10 m after 25 frames, ~1e-16 m after 50); 100 frames leave a wide margin.
  const int frames = 100;
  const PoseEkf ekf = ConvergedFilter(truth, frames);
  const PoseVector truth_now = truth.W(frames - 1);
  EXPECT_LT(PositionError(ekf.pose(), truth_now), 1e-9);
  EXPECT_LT(AngleError(ekf.pose(), truth_now), 1e-8);
  EXPECT_LT((PoseRatesOf(ekf.state()) - truth.W_dot()).norm(), 1e-7);
  // Covariance stays symmetric positive definite and has shrunk.
  EXPECT_EQ(ekf.covariance(), ekf.covariance().transpose());
  EXPECT_EQ(ekf.covariance().llt().info(), Eigen::Success);
  EXPECT_LT(ekf.pose_std()[kPoseX], 0.02);
}

TEST(PoseEkfTest, FirstUpdateReducesALargeError) {
  const ConstantVelocityTruth truth;
  PoseEkf ekf(TestCamera(), TestX_EC(), PoseEkfOptions{});
  ekf.Initialize(Perturbed(truth.W(0)));
  const double before = PositionError(ekf.pose(), truth.W(0));
  const PoseUpdateResult result = ekf.Update(truth.Pixels(0), test::AllFound(5), PaperPointsO());
  EXPECT_TRUE(result.updated);
  EXPECT_EQ(result.num_used, 5);
  EXPECT_GT(result.innovation_rms_px, 1.0);
  EXPECT_LT(PositionError(ekf.pose(), truth.W(0)), 0.5 * before);
}

TEST(PoseEkfTest, UpdatesWithThreeOfFiveFeatures) {
  const ConstantVelocityTruth truth;
  PoseEkf ekf = ConvergedFilter(truth, 30);
  ekf.Predict(kDt);
  Eigen::Matrix2Xd uv = truth.Pixels(30);
  std::vector<bool> found = test::AllFound(5);
  found[1] = false;
  uv.col(3).setConstant(kNaN);  // flagged found but NaN: unusable as well
  const PoseUpdateResult result = ekf.Update(uv, found, PaperPointsO());
  EXPECT_TRUE(result.updated);
  EXPECT_EQ(result.num_used, 3);
  EXPECT_TRUE(ekf.state().allFinite());
  EXPECT_LT(PositionError(ekf.pose(), truth.W(30)), 1e-3);
}

TEST(PoseEkfTest, TwoFeaturesOnlyPredict) {
  const ConstantVelocityTruth truth;
  PoseEkf ekf = ConvergedFilter(truth, 30);
  ekf.Predict(kDt);
  const PoseState predicted = ekf.state();
  const PoseCovariance predicted_P = ekf.covariance();
  std::vector<bool> found = {true, false, false, true, false};
  const PoseUpdateResult result = ekf.Update(truth.Pixels(30), found, PaperPointsO());
  EXPECT_FALSE(result.updated);
  EXPECT_EQ(result.num_used, 0);
  EXPECT_EQ(ekf.state(), predicted);
  EXPECT_EQ(ekf.covariance(), predicted_P);
}

TEST(PoseEkfTest, PredictAdvancesByTheRatesAndGrowsTheCovariance) {
  PoseEkf ekf(TestCamera(), TestX_EC(), PoseEkfOptions{});
  PoseVector W, W_dot;
  W << 0.0, -0.2, 0.05, 0.1, 0.2, 0.3;
  W_dot << 0.1, 0.2, 0.3, -0.1, -0.2, -0.3;
  ekf.Initialize(W, W_dot);
  const PoseCovariance P0 = ekf.covariance();
  ekf.Predict(0.5);
  EXPECT_TRUE(ekf.pose().isApprox(W + 0.5 * W_dot, 1e-14));
  for (int i = 0; i < kPoseStateSize; ++i) EXPECT_GT(ekf.covariance()(i, i), P0(i, i));
  EXPECT_THROW(ekf.Predict(-0.01), std::invalid_argument);
  EXPECT_THROW(ekf.Predict(kNaN), std::invalid_argument);
}

TEST(PoseEkfTest, GateRejectsA50PixelOutlier) {
  const ConstantVelocityTruth truth;
  PoseEkfOptions options;
  options.gate_chi2 = 13.8;  // 99.9 % for 2 dof
  PoseEkf ekf = ConvergedFilter(truth, 60, options);
  ekf.Predict(kDt);
  Eigen::Matrix2Xd uv = truth.Pixels(60);
  uv(0, 2) += 50.0;
  const PoseUpdateResult result = ekf.Update(uv, test::AllFound(5), PaperPointsO());
  EXPECT_TRUE(result.updated);
  EXPECT_EQ(result.num_used, 4);
  EXPECT_EQ(result.num_gated, 1);
  EXPECT_EQ(result.gated, std::vector<int>{2});
  EXPECT_LT(PositionError(ekf.pose(), truth.W(60)), 1e-5);
}

TEST(PoseEkfTest, WithoutTheGateTheOutlierPullsTheEstimate) {
  // The counterpart of the gate test: the same outlier, no gate, a visible error.
  const ConstantVelocityTruth truth;
  PoseEkf ekf = ConvergedFilter(truth, 60);
  ekf.Predict(kDt);
  Eigen::Matrix2Xd uv = truth.Pixels(60);
  uv(0, 2) += 50.0;
  const PoseUpdateResult result = ekf.Update(uv, test::AllFound(5), PaperPointsO());
  EXPECT_EQ(result.num_used, 5);
  EXPECT_EQ(result.num_gated, 0);
  EXPECT_GT(PositionError(ekf.pose(), truth.W(60)), 1e-4);
}

TEST(PoseEkfTest, WithThreeOrFourFeaturesTheGateRejectsNone) {
  // Three points fix a perspective pose only up to P3P's ambiguity, so the gate never leaves
  // fewer than four (feature_gate.h): with three or four visible it keeps them all.
  const ConstantVelocityTruth truth;
  PoseEkfOptions options;
  options.gate_chi2 = 13.8;
  for (const std::vector<bool>& found : {std::vector<bool>{true, true, false, false, true},
                                         std::vector<bool>{true, true, true, false, true}}) {
    PoseEkf ekf = ConvergedFilter(truth, 60, options);
    ekf.Predict(kDt);
    Eigen::Matrix2Xd uv = truth.Pixels(60);
    uv(1, 0) -= 50.0;
    const PoseUpdateResult result = ekf.Update(uv, found, PaperPointsO());
    EXPECT_TRUE(result.updated);
    EXPECT_TRUE(result.gated.empty());
    EXPECT_TRUE(result.gate_overridden);
  }
}

TEST(PoseEkfTest, AGateRejectingMostFeaturesIsOverridden) {
  // Every feature 30 px off: the prediction is wrong, not the five measurements.
  const ConstantVelocityTruth truth;
  PoseEkfOptions options;
  options.gate_chi2 = 13.8;
  PoseEkf ekf = ConvergedFilter(truth, 60, options);
  ekf.Predict(kDt);
  Eigen::Matrix2Xd uv = truth.Pixels(60);
  uv.row(0).array() += 30.0;
  PoseUpdateResult result = ekf.Update(uv, test::AllFound(5), PaperPointsO());
  EXPECT_TRUE(result.updated);
  EXPECT_TRUE(result.gate_overridden);
  EXPECT_EQ(result.num_used, 5);
  EXPECT_EQ(result.num_gated, 0);
  // apply_gate = false: the outlier is used.
  ekf = ConvergedFilter(truth, 60, options);
  ekf.Predict(kDt);
  uv = truth.Pixels(60);
  uv(0, 2) += 50.0;
  result = ekf.Update(uv, test::AllFound(5), PaperPointsO(), {}, /* apply_gate = */ false);
  EXPECT_EQ(result.num_used, 5);
  EXPECT_FALSE(result.gate_overridden);
}

TEST(PoseEkfTest, ModelCovarianceWidensTheGate) {
  // An uncertain model (1 cm per coordinate: 32 px at 0.25 m) makes a 50 px residual
  // plausible, so the gate keeps the feature; a certain one (0.1 mm) does not.
  const ConstantVelocityTruth truth;
  PoseEkfOptions options;
  options.gate_chi2 = 13.8;
  for (const double model_std : {0.01, 1e-4}) {
    PoseEkf ekf = ConvergedFilter(truth, 60, options);
    ekf.Predict(kDt);
    Eigen::Matrix2Xd uv = truth.Pixels(60);
    uv(0, 2) += 50.0;
    const std::vector<Matrix3> covariances(5, model_std * model_std * Matrix3::Identity());
    const PoseUpdateResult result =
        ekf.Update(uv, test::AllFound(5), PaperPointsO(), covariances);
    EXPECT_EQ(result.num_gated, model_std > 1e-3 ? 0 : 1) << "model std " << model_std;
  }
  PoseEkf ekf = ConvergedFilter(truth, 60, options);
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] {
        ekf.Update(truth.Pixels(60), test::AllFound(5), PaperPointsO(),
                   std::vector<Matrix3>(3, Matrix3::Zero()));
      },
      {"expected no point covariances or 5, received 3"});
}

// A static relative pose seen with pixel noise: the still prediction integrates every frame,
// so the pose std falls as 1 / sqrt(frames), where the constant-velocity model's settles.
TEST(PoseEkfTest, StillPredictionIntegratesEveryFrame) {
  const ConstantVelocityTruth truth;
  const PoseVector W = truth.W(0);
  const Eigen::Matrix2Xd exact = truth.Pixels(0);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.5);
  PoseEkf moving(TestCamera(), TestX_EC(), PoseEkfOptions{});
  PoseEkf still(TestCamera(), TestX_EC(), PoseEkfOptions{});
  moving.Initialize(Perturbed(W));
  still.Initialize(Perturbed(W));
  std::vector<double> std_at;
  for (int k = 0; k < 400; ++k) {
    Eigen::Matrix2Xd uv = exact;
    for (int i = 0; i < uv.size(); ++i) uv.data()[i] += noise(rng);
    if (k > 0) {
      moving.Predict(kDt);
      still.PredictStill(Pose::Identity());
    }
    moving.Update(uv, test::AllFound(5), PaperPointsO());
    still.Update(uv, test::AllFound(5), PaperPointsO());
    if (k == 99 || k == 399) std_at.push_back(still.pose_std()[kPoseZ]);
  }
  // Four times the frames: half the std (information adds up, nothing leaks out).
  EXPECT_NEAR(std_at[1] / std_at[0], 0.5, 0.02);
  EXPECT_LT(still.pose_std()[kPoseZ], 0.5 * moving.pose_std()[kPoseZ]);
  EXPECT_EQ(PoseRatesOf(still.state()), PoseVector::Zero());
  EXPECT_EQ(still.covariance(), still.covariance().transpose());
  // The rates' covariance is zero while still, the pose block positive definite.
  EXPECT_EQ((still.covariance().bottomRightCorner<1, 1>()(0, 0)), 0.0);
  const Eigen::Matrix<double, 6, 6> P_pose = [&] {
    Eigen::Matrix<double, 6, 6> P;
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) P(i, j) = still.covariance()(PositionIndexOf(i), PositionIndexOf(j));
    }
    return P;
  }();
  EXPECT_EQ(P_pose.llt().info(), Eigen::Success);
  // Released: the rates get their initial std back.
  still.ReleaseRates();
  EXPECT_NEAR(std::sqrt(still.covariance()(RateIndexOf(0), RateIndexOf(0))),
              PoseEkfOptions{}.initial_linear_rate_std, 1e-15);
}

TEST(PoseEkfTest, StillPredictionMovesThePoseByTheMeasuredFlangeMotion) {
  const ConstantVelocityTruth truth;
  PoseEkf ekf(TestCamera(), TestX_EC(), PoseEkfOptions{});
  const PoseVector W = truth.W(0);
  ekf.Initialize(W, truth.W_dot());
  // The flange moved by X_{E_{k-1} E_k}; the static target is then at X_{E_k E_{k-1}} X_{E_{k-1}O}.
  const Pose X_Ekm1Ek = MakePose(RotationFromRpy(Vector3(0.001, -0.002, 0.0005)),
                                 Vector3(0.0002, -0.0001, 0.0003));
  const Pose X_EkEkm1 = X_Ekm1Ek.inverse();
  ekf.PredictStill(X_EkEkm1);
  const Pose expected = X_EkEkm1 * PoseFromVector(W);
  EXPECT_LT(PositionError(ekf.pose(), PoseVectorFromPose(expected)), 1e-12);
  EXPECT_LT(AngleError(ekf.pose(), PoseVectorFromPose(expected)), 1e-12);
  EXPECT_EQ(PoseRatesOf(ekf.state()), PoseVector::Zero());
}

TEST(PoseEkfTest, StillOptionsMustBeNonNegative) {
  PoseEkfOptions options;
  options.still_translation = -1e-4;
  EXPECT_THROW(options.Validate(), std::invalid_argument);
  options.still_translation = 1e-4;
  options.still_rotation = kNaN;
  EXPECT_THROW(options.Validate(), std::invalid_argument);
}

TEST(PoseEkfTest, WrongSizesThrow) {
  const ConstantVelocityTruth truth;
  PoseEkf ekf(TestCamera(), TestX_EC(), PoseEkfOptions{});
  ekf.Initialize(truth.W(0));
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { ekf.Update(truth.Pixels(0).leftCols(4), test::AllFound(5), PaperPointsO()); },
      {"expected 5 features", "received 4 positions and 5 flags"});
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { ekf.Update(truth.Pixels(0), test::AllFound(4), PaperPointsO()); },
      {"expected 5 features", "4 flags"});
}

TEST(PoseEkfTest, UseBeforeInitializeThrowsLogicError) {
  const ConstantVelocityTruth truth;
  PoseEkf ekf(TestCamera(), TestX_EC(), PoseEkfOptions{});
  EXPECT_FALSE(ekf.initialized());
  EXPECT_THROW(ekf.Predict(kDt), std::logic_error);
  EXPECT_THROW(ekf.Update(truth.Pixels(0), test::AllFound(5), PaperPointsO()),
               std::logic_error);
}

TEST(PoseEkfTest, InvalidOptionsOrInitialStateThrow) {
  PoseEkfOptions options;
  options.min_features = 2;
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { PoseEkf ekf(TestCamera(), TestX_EC(), options); }, {"min_features", "received 2"});
  options = PoseEkfOptions{};
  options.pixel_std = 0.0;
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { PoseEkf ekf(TestCamera(), TestX_EC(), options); }, {"pixel_std"});
  options = PoseEkfOptions{};
  options.gate_chi2 = -1.0;
  EXPECT_THROW(PoseEkf(TestCamera(), TestX_EC(), options), std::invalid_argument);
  PoseEkf ekf(TestCamera(), TestX_EC(), PoseEkfOptions{});
  PoseVector W = PoseVector::Zero();
  W[kPoseTheta] = kNaN;
  EXPECT_THROW(ekf.Initialize(W), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
