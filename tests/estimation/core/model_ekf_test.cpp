#include "estimation/core/model_ekf.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "estimation/core/midpoint.h"
#include "test_support/paper_target.h"
#include "test_support/synthetic_scene.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::PaperLayout;
using test::PaperModelVector;
using test::SyntheticScene;

// Exact measurements from view pairs 0.6 rad apart on the orbit, with the covariance of
// `pixel_std` pixel noise.
ModelMeasurement ExactMeasurement(const SyntheticScene& scene, int pair, double pixel_std) {
  const double phase = 0.3 * pair;
  const View previous = scene.ViewFrom(scene.OrbitX_BC(phase), 1);
  const View current = scene.ViewFrom(scene.OrbitX_BC(phase + 0.6, 0.08, 0.22), 2);
  ModelMeasurement measurement;
  ModelSkip why;
  EXPECT_TRUE(BuildModelMeasurement(scene.camera(), PaperLayout(), scene.X_EC(), previous,
                                    current, {pixel_std, 0.0}, &measurement, &why))
      << why.reason;
  return measurement;
}

Eigen::VectorXd WrongStart() {
  Eigen::VectorXd error(9);
  error << 0.02, -0.02, 0.02, -0.02, 0.02, 0.02, -0.02, -0.02, 0.02;  // 2 cm each
  return PaperModelVector() + error;
}

Eigen::MatrixXd PriorCovariance(double std) {
  return std * std * Eigen::MatrixXd::Identity(9, 9);
}

TEST(ModelEkfTest, ConvergesToTheTrueModelWithExactMeasurements) {
  const SyntheticScene scene;
  ModelEkf ekf(PaperLayout(), ModelEkfOptions{});
  ekf.Initialize(WrongStart(), PriorCovariance(0.02));
  double last_error = (ekf.beta_O() - PaperModelVector()).cwiseAbs().maxCoeff();
  for (int pair = 0; pair < 10; ++pair) {
    const ModelUpdateResult result = ekf.Update(ExactMeasurement(scene, pair, 0.5));
    const double error = (ekf.beta_O() - PaperModelVector()).cwiseAbs().maxCoeff();
    EXPECT_LT(error, last_error) << "update " << pair;
    last_error = error;
    // With the frame's noise in R_k only the 9 free residual components remain.
    EXPECT_EQ(result.dof, 9);
    EXPECT_GE(result.nis, 0.0);
  }
  EXPECT_EQ(ekf.num_updates(), 10);
  // With 0.5 px assumed noise the prior keeps a pull that shrinks like 1 / updates.
  EXPECT_LT(last_error, 2e-5);
  EXPECT_LT((ekf.points_O() - test::PaperPointsO()).cwiseAbs().maxCoeff(), 2e-5);
}

TEST(ModelEkfTest, ConvergesToTheTrueModelExactlyWhenTheMeasurementIsTrusted) {
  const SyntheticScene scene;
  ModelEkf ekf(PaperLayout(), ModelEkfOptions{});
  ekf.Initialize(WrongStart(), PriorCovariance(0.02));
  for (int pair = 0; pair < 3; ++pair) ekf.Update(ExactMeasurement(scene, pair, 1e-3));
  EXPECT_LT((ekf.beta_O() - PaperModelVector()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ModelEkfTest, CovarianceShrinksAndStaysSymmetricPositiveDefinite) {
  const SyntheticScene scene;
  ModelEkf ekf(PaperLayout(), ModelEkfOptions{});
  ekf.Initialize(WrongStart(), PriorCovariance(0.02));
  ekf.Update(ExactMeasurement(scene, 0, 0.5));
  const Eigen::MatrixXd P1 = ekf.covariance();
  ekf.Update(ExactMeasurement(scene, 1, 0.5));
  const Eigen::MatrixXd& P2 = ekf.covariance();
  EXPECT_EQ(P2, P2.transpose());
  EXPECT_EQ(P2.llt().info(), Eigen::Success);
  for (int i = 0; i < 9; ++i) {
    EXPECT_LT(P1(i, i), 0.02 * 0.02);
    EXPECT_LT(P2(i, i), P1(i, i));
  }
  // points_std mirrors the diagonal in point layout, zero where the frame fixes a zero.
  const Eigen::Matrix3Xd std_O = ekf.points_std();
  EXPECT_NEAR(std_O(0, 0), std::sqrt(P2(0, 0)), 1e-15);
  EXPECT_NEAR(std_O(1, 3), std::sqrt(P2(8, 8)), 1e-15);
  EXPECT_EQ(std_O(1, 0), 0.0);
  EXPECT_EQ(std_O.col(4).norm(), 0.0);
}

TEST(ModelEkfTest, UnmeasuredPointKeepsItsEstimate) {
  const SyntheticScene scene;
  ModelEkf ekf(PaperLayout(), ModelEkfOptions{});
  ekf.Initialize(WrongStart(), PriorCovariance(0.02));
  const View previous = scene.ViewFrom(scene.OrbitX_BC(0.0), 1);
  View current = scene.ViewFrom(scene.OrbitX_BC(0.6), 2);
  current.found[2] = false;  // feature 3
  ModelMeasurement measurement;
  ModelSkip why;
  ASSERT_TRUE(BuildModelMeasurement(scene.camera(), PaperLayout(), scene.X_EC(), previous,
                                    current, {0.5, 0.0}, &measurement, &why))
      << why.reason;
  ekf.Update(measurement);
  // beta indices 4..6 are X3 Y3 Z3.
  EXPECT_EQ(ekf.beta_O().segment<3>(4), WrongStart().segment<3>(4));
  EXPECT_LT((ekf.beta_O().head<4>() - PaperModelVector().head<4>()).cwiseAbs().maxCoeff(),
            1e-4);
}

TEST(ModelEkfTest, PointCovariancesAreTheBlocksOfP) {
  ModelEkf ekf(PaperLayout(), ModelEkfOptions());
  for (const Matrix3& block : ekf.point_covariances()) EXPECT_EQ(block, Matrix3::Zero());
  // P with distinct entries: P(a, b) = 1 + a + 10 b, made symmetric.
  Eigen::MatrixXd P(9, 9);
  for (int a = 0; a < 9; ++a) {
    for (int b = 0; b < 9; ++b) P(a, b) = 1.0 + std::min(a, b) + 10.0 * std::max(a, b);
  }
  ekf.Initialize(PaperModelVector(), P);
  const std::vector<Matrix3> blocks = ekf.point_covariances();
  ASSERT_EQ(blocks.size(), 5u);
  // beta_O = X1; X2 Y2 Z2; X3 Y3 Z3; X4 Y4 (eq. 15); point 5 is the origin.
  EXPECT_EQ(blocks[0](0, 0), P(0, 0));
  EXPECT_EQ((blocks[0].bottomRightCorner<2, 2>()), Eigen::Matrix2d::Zero());
  EXPECT_EQ(blocks[1], (P.block<3, 3>(1, 1)));
  EXPECT_EQ(blocks[2], (P.block<3, 3>(4, 4)));
  EXPECT_EQ((blocks[3].topLeftCorner<2, 2>()), (P.block<2, 2>(7, 7)));
  EXPECT_EQ(blocks[3].row(2).norm(), 0.0);
  EXPECT_EQ(blocks[4], Matrix3::Zero());
}

TEST(ModelEkfTest, NoiseScaleInflatesThisUpdatesMeasurementNoise) {
  const SyntheticScene scene;
  ModelEkf plain(PaperLayout(), ModelEkfOptions{});
  ModelEkf inflated(PaperLayout(), ModelEkfOptions{});
  plain.Initialize(WrongStart(), PriorCovariance(0.02));
  inflated.Initialize(WrongStart(), PriorCovariance(0.02));
  const ModelMeasurement z = ExactMeasurement(scene, 0, 0.5);
  const ModelUpdateResult a = plain.Update(z);
  const ModelUpdateResult b = inflated.Update(z, 2.0);
  for (int i = 0; i < 9; ++i) EXPECT_GT(inflated.covariance()(i, i), plain.covariance()(i, i));
  EXPECT_LT(b.nis, a.nis);
  // The same as measurement_noise_scale = 2.
  ModelEkfOptions options;
  options.measurement_noise_scale = 2.0;
  ModelEkf scaled(PaperLayout(), options);
  scaled.Initialize(WrongStart(), PriorCovariance(0.02));
  scaled.Update(z);
  EXPECT_LT((scaled.covariance() - inflated.covariance()).cwiseAbs().maxCoeff(), 1e-18);
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { plain.Update(z, 0.0); }, {"noise_scale: expected a finite number > 0", "received 0"});
}

// estimate_target_pose: the start's X_BO 20 deg and 3 cm off.
Pose WrongTargetPose(const SyntheticScene& scene) {
  TargetPoseDelta delta;
  delta << 0.2, -0.25, 0.15, 0.03, -0.02, 0.01;
  return PerturbTargetPose(scene.X_BO(), delta);
}

ModelEkfOptions TargetPoseOptions() {
  ModelEkfOptions options;
  options.estimate_target_pose = true;
  return options;
}

TEST(ModelEkfTest, WithTheTargetPoseExactMeasurementsGiveTheTrueModelAndPose) {
  const SyntheticScene scene;
  ModelEkf ekf(PaperLayout(), TargetPoseOptions());
  ekf.Initialize(WrongStart(), PriorCovariance(0.02), WrongTargetPose(scene));
  for (int pair = 0; pair < 3; ++pair) {
    const ModelUpdateResult result = ekf.Update(ExactMeasurement(scene, pair, 1e-3));
    EXPECT_EQ(result.dof, 15);  // all five points in B, the origin included
  }
  EXPECT_LT((ekf.beta_O() - PaperModelVector()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(test::TranslationError(ekf.X_BO(), scene.X_BO()), 1e-9);
  EXPECT_LT(test::RotationError(ekf.X_BO(), scene.X_BO()), 1e-8);
}

TEST(ModelEkfTest, WithTheTargetPoseTheErrorAndCovarianceShrink) {
  const SyntheticScene scene;
  ModelEkf ekf(PaperLayout(), TargetPoseOptions());
  ekf.Initialize(WrongStart(), PriorCovariance(0.02), WrongTargetPose(scene));
  EXPECT_EQ(ekf.covariance().rows(), 9);
  EXPECT_EQ(ekf.state_covariance().rows(), 15);
  const Eigen::Matrix<double, 6, 6> P_pose0 = ekf.target_pose_covariance();
  EXPECT_NEAR(P_pose0(0, 0), 0.5 * 0.5, 1e-15);
  EXPECT_NEAR(P_pose0(5, 5), 0.05 * 0.05, 1e-15);
  double last_error = (ekf.beta_O() - PaperModelVector()).cwiseAbs().maxCoeff();
  for (int pair = 0; pair < 6; ++pair) {
    ekf.Update(ExactMeasurement(scene, pair, 0.5));
    const double error = (ekf.beta_O() - PaperModelVector()).cwiseAbs().maxCoeff();
    EXPECT_LT(error, last_error) << "update " << pair;
    last_error = error;
  }
  EXPECT_LT(last_error, 2e-5);
  const Eigen::MatrixXd& P = ekf.state_covariance();
  EXPECT_EQ(P, P.transpose());
  EXPECT_EQ(P.llt().info(), Eigen::Success);
  for (int i = 0; i < 6; ++i) EXPECT_LT(ekf.target_pose_covariance()(i, i), 1e-3 * P_pose0(i, i));
}

TEST(ModelEkfTest, TheTargetPoseNeedsAStartPose) {
  ModelEkf ekf(PaperLayout(), TargetPoseOptions());
  test::ExpectThrowWithMessage<std::logic_error>(
      [&] { ekf.Initialize(PaperModelVector(), PriorCovariance(0.02)); },
      {"estimate_target_pose needs the start's target pose X_BO"});
  ModelEkfOptions options = TargetPoseOptions();
  options.initial_target_angle_std = 0.0;
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { ModelEkf(PaperLayout(), options); },
      {"initial_target_angle_std: expected a finite number > 0", "received 0"});
  options = TargetPoseOptions();
  options.initial_target_position_std = -1.0;
  EXPECT_THROW(ModelEkf(PaperLayout(), options), std::invalid_argument);
}

TEST(ModelEkfTest, MisuseThrows) {
  ModelEkf ekf(PaperLayout(), ModelEkfOptions{});
  EXPECT_FALSE(ekf.initialized());
  EXPECT_THROW(ekf.Update(ModelMeasurement{}), std::logic_error);
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { ekf.Initialize(Eigen::VectorXd::Zero(8), PriorCovariance(0.02)); },
      {"expected a model vector of 9", "received 8"});
  Eigen::VectorXd beta = PaperModelVector();
  beta[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ekf.Initialize(beta, PriorCovariance(0.02)), std::invalid_argument);
  ModelEkfOptions options;
  options.measurement_noise_scale = 0.0;
  EXPECT_THROW(ModelEkf(PaperLayout(), options), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs

namespace pbvs {
namespace {

ModelEkfOptions WindowOptions(int window) {
  ModelEkfOptions options = TargetPoseOptions();
  options.relinearisation_window = window;
  return options;
}

// A prior much tighter than the pairs (never outweighed, so it always counts): the window's
// MAP over its first pair is the iterated EKF's update, mean and covariance. While the
// start's guess counts, the first window grows to 16 windows' worth of pairs before it is
// folded (folding it would keep the guess's pull for good).
TEST(ModelEkfTest, AWindowOfOnePairIsTheIteratedUpdate) {
  const SyntheticScene scene;
  ModelEkf iterated(PaperLayout(), TargetPoseOptions());
  ModelEkf windowed(PaperLayout(), WindowOptions(1));
  const Eigen::VectorXd start = PaperModelVector() + Eigen::VectorXd::Constant(9, 2e-4);
  for (ModelEkf* ekf : {&iterated, &windowed}) {
    ekf->Initialize(start, PriorCovariance(1e-4), scene.X_BO());
  }
  const ModelMeasurement z = ExactMeasurement(scene, 0, 0.5);
  const ModelUpdateResult a = iterated.Update(z);
  const ModelUpdateResult b = windowed.Update(z);
  EXPECT_NEAR(a.nis, b.nis, 1e-6 * a.nis);
  EXPECT_LT((iterated.beta_O() - windowed.beta_O()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((iterated.state_covariance() - windowed.state_covariance()).cwiseAbs().maxCoeff(),
            1e-9 * iterated.state_covariance().cwiseAbs().maxCoeff());
  EXPECT_EQ(windowed.window_size(), 1);
  for (int pair = 1; pair < 15; ++pair) windowed.Update(ExactMeasurement(scene, pair, 0.5));
  EXPECT_EQ(windowed.window_size(), 15);
  windowed.Update(ExactMeasurement(scene, 15, 0.5));
  EXPECT_EQ(windowed.window_size(), 0);  // folded at 16 pairs
  // The guess, far tighter than the pairs, was not dropped: the estimate keeps its pull.
  EXPECT_GT((windowed.beta_O() - PaperModelVector()).cwiseAbs().maxCoeff(), 1e-5);
}

// From the 2 cm, 20 deg start, exact pairs with the covariance of 0.5 px noise (the filter
// believes them only that much): the iterated EKF keeps its first linearisation and the
// start's pull; the window re-solves them and drops the start once outweighed, so it ends
// exact.
TEST(ModelEkfTest, AWindowEndsExactOnExactPairsFromAWrongStart) {
  const SyntheticScene scene;
  ModelEkf iterated(PaperLayout(), TargetPoseOptions());
  ModelEkf windowed(PaperLayout(), WindowOptions(30));
  for (ModelEkf* ekf : {&iterated, &windowed}) {
    ekf->Initialize(WrongStart(), PriorCovariance(0.02), WrongTargetPose(scene));
    for (int pair = 0; pair < 6; ++pair) ekf->Update(ExactMeasurement(scene, pair, 0.5));
  }
  EXPECT_EQ(windowed.window_size(), 6);
  const double windowed_error = (windowed.beta_O() - PaperModelVector()).cwiseAbs().maxCoeff();
  const double iterated_error = (iterated.beta_O() - PaperModelVector()).cwiseAbs().maxCoeff();
  EXPECT_LT(windowed_error, 1e-9);
  EXPECT_GT(iterated_error, 1e3 * windowed_error);
  EXPECT_LT(test::TranslationError(windowed.X_BO(), scene.X_BO()), 1e-9);
  EXPECT_LT(test::RotationError(windowed.X_BO(), scene.X_BO()), 1e-8);
  const Eigen::MatrixXd& P = windowed.state_covariance();
  EXPECT_EQ(P, P.transpose());
  EXPECT_EQ(P.llt().info(), Eigen::Success);
}

// A full window is folded into the next one's prior, which then always counts: the state
// stays exact and the window restarts.
TEST(ModelEkfTest, AFullWindowIsFoldedAndANewOneBegins) {
  const SyntheticScene scene;
  ModelEkf ekf(PaperLayout(), WindowOptions(3));
  ekf.Initialize(WrongStart(), PriorCovariance(0.02), WrongTargetPose(scene));
  for (int pair = 0; pair < 5; ++pair) ekf.Update(ExactMeasurement(scene, pair, 0.5));
  EXPECT_EQ(ekf.window_size(), 2);
  EXPECT_LT((ekf.beta_O() - PaperModelVector()).cwiseAbs().maxCoeff(), 1e-9);
  // Re-initialising starts a window whose prior is a guess again.
  ekf.Initialize(WrongStart(), PriorCovariance(0.02), WrongTargetPose(scene));
  EXPECT_EQ(ekf.window_size(), 0);
}

TEST(ModelEkfTest, TheWindowNeedsTheTargetPoseAndAWidthOfZeroOrMore) {
  ModelEkfOptions options;
  options.relinearisation_window = 4;
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { ModelEkf(PaperLayout(), options); },
      {"relinearisation_window: expected estimate_target_pose: true", "received estimate_target_pose: false"});
  options = WindowOptions(-1);
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { ModelEkf(PaperLayout(), options); },
      {"relinearisation_window: expected an integer >= 0", "received -1"});
}


// When the first window can grow no more, the guess is dropped all the same if the pairs
// carry at least its information in every direction (not 100 times): the window is then the
// pairs' own least squares and exact pairs end exact.
TEST(ModelEkfTest, AtItsLargestTheFirstWindowDropsAGuessThePairsOutweigh) {
  const SyntheticScene scene;
  // Close to the truth so that every pair is in front of the cameras; a prior as strong as a
  // few pairs, so that 16 of them outweigh it, but not 100 times.
  const Eigen::VectorXd start = PaperModelVector() + Eigen::VectorXd::Constant(9, 2e-4);
  ModelEkf ekf(PaperLayout(), WindowOptions(1));
  ekf.Initialize(start, PriorCovariance(3e-4), scene.X_BO());
  for (int pair = 0; pair < 15; ++pair) ekf.Update(ExactMeasurement(scene, pair, 0.5));
  EXPECT_GT((ekf.beta_O() - PaperModelVector()).cwiseAbs().maxCoeff(), 1e-7);  // still pulled
  ekf.Update(ExactMeasurement(scene, 15, 0.5));
  EXPECT_EQ(ekf.window_size(), 0);
  EXPECT_LT((ekf.beta_O() - PaperModelVector()).cwiseAbs().maxCoeff(), 1e-10);
}

PairNoiseModel NoiseModel(const SyntheticScene& scene, double pixel_std) {
  return PairNoiseModel{scene.camera(), pixel_std};
}

// noise_at_estimate: the pair's R_k is the triangulation's noise at the estimate's prediction
// of its points. At the true state, that is the covariance of the exact images of the true
// points, whatever the pair's noise: the NIS is the residual under H P H^T + R_true.
TEST(ModelEkfTest, WithNoiseAtEstimateRIsEvaluatedAtThePredictedPoints) {
  const SyntheticScene scene;
  ModelEkfOptions options = WindowOptions(30);
  options.noise_at_estimate = true;
  const PairNoiseModel noise = NoiseModel(scene, 0.5);
  ModelEkf ekf(PaperLayout(), options, &noise);
  ekf.Initialize(PaperModelVector(), PriorCovariance(1e-3), scene.X_BO());
  // A noisy pair: its midpoints are off the truth, so R at them differs from R at the truth.
  const View previous = scene.ViewFrom(scene.OrbitX_BC(0.0), 1);
  View current = scene.ViewFrom(scene.OrbitX_BC(0.6, 0.08, 0.22), 2);
  for (int j = 0; j < current.uv_px.cols(); ++j) current.uv_px.col(j) += Vector2(1.5, -1.0);
  ModelMeasurement z;
  ModelSkip why;
  ASSERT_TRUE(BuildModelMeasurement(scene.camera(), PaperLayout(), scene.X_EC(), previous,
                                    current, {0.5, 0.0}, &z, &why))
      << why.reason;
  const BasePointMeasurement m = BasePointMeasurementOf(z);
  Eigen::MatrixXd R_true = Eigen::MatrixXd::Zero(m.p_B.size(), m.p_B.size());
  for (size_t k = 0; k < m.point_indices.size(); ++k) {
    const Vector3 p_B = scene.X_BO() * scene.points_O().col(m.point_indices[k]);
    R_true.block<3, 3>(3 * k, 3 * k) = MidpointCovarianceAt(
        scene.camera(), z.X_BC_previous, z.X_BC_current, p_B, 0.5);
  }
  ASSERT_GT((R_true - m.covariance).norm(), 1e-3 * m.covariance.norm());
  const Eigen::MatrixXd H =
      BasePointOutputJacobian(PaperLayout(), scene.X_BO(), PaperModelVector(), m.point_indices);
  const Eigen::VectorXd r =
      m.p_B - BasePointOutput(PaperLayout(), scene.X_BO(), PaperModelVector(), m.point_indices);
  const Eigen::MatrixXd S = H * ekf.state_covariance() * H.transpose() + R_true;
  const double expected = r.dot(S.ldlt().solve(r));
  EXPECT_NEAR(ekf.Update(z).nis, expected, 1e-9 * expected);
}

TEST(ModelEkfTest, NoiseAtEstimateNeedsTheTargetPoseAndANoiseModel) {
  const SyntheticScene scene;
  ModelEkfOptions options;
  options.noise_at_estimate = true;
  const PairNoiseModel noise = NoiseModel(scene, 0.5);
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { ModelEkf(PaperLayout(), options, &noise); },
      {"noise_at_estimate: expected estimate_target_pose: true", "received estimate_target_pose: false"});
  options = TargetPoseOptions();
  options.noise_at_estimate = true;
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { ModelEkf(PaperLayout(), options); },
      {"noise_at_estimate: expected the pairs' noise model", "received none"});
  const PairNoiseModel bad = NoiseModel(scene, 0.0);
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { ModelEkf(PaperLayout(), options, &bad); },
      {"pair noise model pixel_std: expected a finite number > 0", "received 0"});
}

}  // namespace
}  // namespace pbvs
