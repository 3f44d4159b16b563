#include "analysis/bundle_adjustment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "analysis/cramer_rao.h"
#include "analysis/hand_eye_observability.h"
#include "estimation/init/estimator_start.h"
#include "test_support/config_test_support.h"
#include "test_support/synthetic_scene.h"

namespace pbvs {
namespace {

using test::Contains;
using test::ErrorOf;
using test::PaperLayout;
using test::SyntheticScene;

constexpr double kPixelStd = 0.5;  // px

std::vector<View> OrbitViews(const SyntheticScene& scene, int count) {
  std::vector<View> views;
  for (int k = 0; k < count; ++k) {
    views.push_back(scene.ViewFrom(scene.OrbitX_BC(2.0 * M_PI * k / count), 33333 * k));
  }
  return views;
}

std::vector<Pose> CameraPoses(const SyntheticScene& scene, const std::vector<View>& views) {
  std::vector<Pose> X_BC;
  for (const View& view : views) X_BC.push_back(view.X_BE * scene.X_EC());
  return X_BC;
}

// The true model moved by `offset` m in every free coordinate, alternating in sign.
Eigen::Matrix3Xd PerturbedPoints(const SyntheticScene& scene, double offset) {
  const TargetLayout layout = PaperLayout();
  Eigen::VectorXd beta = layout.ModelVectorFromPoints(scene.points_O());
  for (int i = 0; i < beta.size(); ++i) beta[i] += (i % 2 == 0 ? offset : -offset) * (1 + i % 3);
  return layout.PointsFromModelVector(beta);
}

Pose PerturbedPose(const Pose& X_BO, double angle, const Vector3& p) {
  return X_BO *
         MakePose(Eigen::AngleAxisd(angle, Vector3(1.0, -2.0, 0.5).normalized()).toRotationMatrix(),
                  p);
}

// Wilson-Hilferty approximation of the chi-square quantile with k dof at normal quantile z.
double ChiSquareQuantile(double k, double z) {
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3);
}

TEST(BundleAdjustmentTest, RecoversTheTruthFromAPerturbedStartWithoutNoise) {
  const SyntheticScene scene;
  const TargetLayout layout = PaperLayout();
  std::vector<View> views = OrbitViews(scene, 24);
  views[3].found[2] = false;  // missing features simply contribute nothing
  views[7].found[0] = false;
  const Pose start_X_BO =
      PerturbedPose(scene.X_BO(), 3.0 * M_PI / 180.0, Vector3(0.012, -0.015, 0.008));
  const BundleAdjustmentResult result =
      AdjustBundle(scene.camera(), layout, scene.X_EC(), views, PerturbedPoints(scene, 0.003),
                   start_X_BO, kPixelStd);
  EXPECT_TRUE(result.converged) << result.termination;
  EXPECT_TRUE(Contains(result.termination, "converged"));
  EXPECT_EQ(result.num_views, 24);
  EXPECT_EQ(result.num_measurements, 24 * 5 - 2);
  EXPECT_GT(result.initial_rms_px, 5.0);
  EXPECT_LT(result.rms_px, 1e-6);
  EXPECT_GT(result.iterations, 1);
  const Eigen::VectorXd true_beta = layout.ModelVectorFromPoints(scene.points_O());
  EXPECT_LT((result.beta_O - true_beta).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((result.points_O - scene.points_O()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((result.X_BO.translation() - scene.X_BO().translation()).norm(), 1e-9);
  EXPECT_LT(RotationAngleBetween(result.X_BO.linear(), scene.X_BO().linear()), 1e-9);
}

TEST(BundleAdjustmentTest, ConvergesFromAFarStart) {
  // 5 cm and 20 degrees off, 1 cm per model coordinate.
  const SyntheticScene scene;
  const TargetLayout layout = PaperLayout();
  const BundleAdjustmentResult result = AdjustBundle(
      scene.camera(), layout, scene.X_EC(), OrbitViews(scene, 24), PerturbedPoints(scene, 0.01),
      PerturbedPose(scene.X_BO(), 20.0 * M_PI / 180.0, Vector3(0.05, 0.03, -0.02)), kPixelStd);
  EXPECT_TRUE(result.converged) << result.termination;
  EXPECT_LT((result.points_O - scene.points_O()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(BundleAdjustmentTest, RejectsTrialStepsThatPutAPointBehindACamera) {
  // Cameras 5 cm above the target and a start 4 cm below the table: the first full steps
  // overshoot through the cameras' focal planes.
  const SyntheticScene scene;
  std::vector<View> views;
  for (int k = 0; k < 8; ++k)
    views.push_back(scene.ViewFrom(scene.OrbitX_BC(M_PI * k / 4, 0.03, 0.05)));
  const BundleAdjustmentResult result = AdjustBundle(
      scene.camera(), PaperLayout(), scene.X_EC(), views, scene.points_O(),
      scene.X_BO() * MakePose(Matrix3::Identity(), Vector3(0.0, 0.0, -0.04)), kPixelStd);
  EXPECT_TRUE(result.converged) << result.termination;
  EXPECT_FALSE(Contains(result.termination, " 0 of them with a point behind a camera"))
      << result.termination;
  EXPECT_LT((result.points_O - scene.points_O()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(BundleAdjustmentTest, StartsFromTheRoughEstimateOfTheFirstView) {
  const SyntheticScene scene;
  const TargetLayout layout = PaperLayout();
  const std::vector<View> views = OrbitViews(scene, 24);
  EstimatorStart starter(scene.camera(), layout, scene.X_EC(), StartOptions{});
  const std::optional<StartEstimate> start = starter.Offer(views[0]);
  ASSERT_TRUE(start.has_value());
  const Pose start_X_BO = InitialTargetPose(views[0], start->X_EO);
  EXPECT_TRUE(start_X_BO.isApprox(views[0].X_BE * start->X_EO));
  const BundleAdjustmentResult result = AdjustBundle(scene.camera(), layout, scene.X_EC(), views,
                                                     start->points_O, start_X_BO, kPixelStd);
  EXPECT_TRUE(result.converged) << result.termination;
  EXPECT_LT((result.points_O - scene.points_O()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(BundleAdjustmentTest, CovarianceAtTheTruthIsTheCramerRaoBound) {
  const SyntheticScene scene;
  const TargetLayout layout = PaperLayout();
  const std::vector<View> views = OrbitViews(scene, 24);
  const BundleAdjustmentResult result =
      AdjustBundle(scene.camera(), layout, scene.X_EC(), views, PerturbedPoints(scene, 0.002),
                   PerturbedPose(scene.X_BO(), 0.02, Vector3(0.01, 0.0, 0.0)), kPixelStd);
  const CramerRaoBound bound = ModelCramerRaoBound(
      scene.camera(), layout, scene.points_O(), scene.X_BO(), CameraPoses(scene, views), kPixelStd);
  EXPECT_EQ(result.num_measurements, bound.num_measurements);
  ASSERT_EQ(result.model_covariance.rows(), layout.num_free());
  ASSERT_EQ(result.model_covariance.cols(), layout.num_free());
  EXPECT_TRUE(result.model_covariance.isApprox(bound.model_covariance, 1e-6))
      << "bundle adjustment:\n"
      << result.model_covariance << "\nCramér-Rao bound:\n"
      << bound.model_covariance;
  EXPECT_TRUE(result.model_std.isApprox(bound.model_std, 1e-6));
}

TEST(BundleAdjustmentTest, NormalisedErrorsUnderPixelNoiseAreChiSquare) {
  // Mean over trials of e^T P^-1 e, e = beta_O - truth and P the result's model_covariance:
  // its sum is chi-square with (3p - 6) * trials dof if the estimate is efficient and its
  // covariance honest. Fixed seeds, so the outcome is deterministic.
  const SyntheticScene scene;
  const TargetLayout layout = PaperLayout();
  const std::vector<View> exact = OrbitViews(scene, 24);
  const Eigen::VectorXd true_beta = layout.ModelVectorFromPoints(scene.points_O());
  constexpr int kTrials = 100;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, kPixelStd);
  double sum_nees = 0.0;
  double sum_rms = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::vector<View> views = exact;
    for (View& view : views) {
      for (int j = 0; j < view.uv_px.cols(); ++j) {
        view.uv_px.col(j) += Vector2(noise(rng), noise(rng));
      }
    }
    const BundleAdjustmentResult result =
        AdjustBundle(scene.camera(), layout, scene.X_EC(), views, PerturbedPoints(scene, 0.003),
                     PerturbedPose(scene.X_BO(), 0.03, Vector3(0.01, -0.01, 0.005)), kPixelStd);
    ASSERT_TRUE(result.converged) << "trial " << trial << ": " << result.termination;
    const Eigen::VectorXd e = result.beta_O - true_beta;
    sum_nees += e.dot(result.model_covariance.ldlt().solve(e));
    sum_rms += result.rms_px;
  }
  const double dof = layout.num_free() * kTrials;
  const double mean_nees = sum_nees / kTrials;
  ::testing::Test::RecordProperty("mean_nees", std::to_string(mean_nees));
  ::testing::Test::RecordProperty("mean_rms_px", std::to_string(sum_rms / kTrials));
  EXPECT_GT(mean_nees, ChiSquareQuantile(dof, -1.959964) / kTrials);
  EXPECT_LT(mean_nees, ChiSquareQuantile(dof, 1.959964) / kTrials);
  // The residual RMS is the pixel noise, less the share the 15 unknowns absorb.
  EXPECT_NEAR(sum_rms / kTrials, kPixelStd * std::sqrt(1.0 - 15.0 / 240.0), 0.02);
}

TEST(BundleAdjustmentTest, ReportsNonConvergenceWithoutThrowing) {
  const SyntheticScene scene;
  BundleAdjustmentOptions options;
  options.max_iterations = 1;
  const BundleAdjustmentResult result =
      AdjustBundle(scene.camera(), PaperLayout(), scene.X_EC(), OrbitViews(scene, 24),
                   PerturbedPoints(scene, 0.01),
                   PerturbedPose(scene.X_BO(), 15.0 * M_PI / 180.0, Vector3(0.05, 0.0, 0.0)),
                   kPixelStd, options);
  EXPECT_FALSE(result.converged);
  EXPECT_EQ(result.iterations, 1);
  EXPECT_TRUE(Contains(result.termination, "not converged: reached max_iterations 1"));
  EXPECT_TRUE(std::isfinite(result.rms_px));
  EXPECT_LE(result.rms_px, result.initial_rms_px);
}

TEST(BundleAdjustmentTest, SkipsFeaturesWithNonFinitePixels) {
  const SyntheticScene scene;
  std::vector<View> views = OrbitViews(scene, 12);
  views[0].uv_px(0, 1) = std::numeric_limits<double>::quiet_NaN();
  const BundleAdjustmentResult result =
      AdjustBundle(scene.camera(), PaperLayout(), scene.X_EC(), views, scene.points_O(),
                   scene.X_BO(), kPixelStd);
  EXPECT_EQ(result.num_measurements, 12 * 5 - 1);
  EXPECT_TRUE(result.converged);
}

TEST(BundleAdjustmentTest, ModelOnlyCallKeepsXecAndReportsFullRank) {
  const SyntheticScene scene;
  const BundleAdjustmentResult result =
      AdjustBundle(scene.camera(), PaperLayout(), scene.X_EC(), OrbitViews(scene, 12),
                   PerturbedPoints(scene, 0.002), scene.X_BO(), kPixelStd);
  EXPECT_TRUE(result.X_EC.isApprox(scene.X_EC(), 0.0));
  EXPECT_EQ(result.num_unknowns, 15);
  EXPECT_EQ(result.information_rank, 15);
  EXPECT_TRUE(result.observable());
  EXPECT_TRUE(result.null_directions.empty());
  EXPECT_TRUE(std::isnan(result.X_EC_translation_std.x()));
}

// Hand-eye estimation (options.estimate_hand_eye): views of the study's excitations
// (analysis/hand_eye_observability.h) about the scene's target.
std::vector<View> ExcitationViews(const SyntheticScene& scene,
                                  const HandEyeExcitationOptions& excitation, int frames) {
  std::vector<View> views;
  for (const Pose& X_BC :
       ExcitationCameraPoses(excitation, scene.target_centre_B(), Vector3::UnitZ(), frames)) {
    views.push_back(scene.ViewFrom(X_BC, 33333 * static_cast<int64_t>(views.size())));
  }
  return views;
}

// X_EC off by 5 mm and 2 degrees.
Pose OffX_EC(const Pose& X_EC) {
  return X_EC * MakePose(Eigen::AngleAxisd(2.0 * M_PI / 180.0, Vector3(1.0, 2.0, -1.0).normalized())
                             .toRotationMatrix(),
                         Vector3(0.003, -0.004, 0.0));
}

BundleAdjustmentOptions HandEyeOptions() {
  BundleAdjustmentOptions options;
  options.estimate_hand_eye = true;
  return options;
}

HandEyeBound BoundAt(const SyntheticScene& scene, const std::vector<View>& views) {
  std::vector<Pose> X_BE;
  for (const View& view : views) X_BE.push_back(view.X_BE);
  return HandEyeCramerRaoBound(scene.camera(), PaperLayout(), scene.points_O(), scene.X_BO(),
                               scene.X_EC(), X_BE);
}

TEST(BundleAdjustmentHandEyeTest, RecoversXecAndTheModelWithoutNoise) {
  const SyntheticScene scene;
  const TargetLayout layout = PaperLayout();
  const std::vector<View> views = ExcitationViews(scene, RichHandEyeExcitation(), 150);
  const BundleAdjustmentResult result = AdjustBundle(
      scene.camera(), layout, OffX_EC(scene.X_EC()), views, PerturbedPoints(scene, 0.003),
      PerturbedPose(scene.X_BO(), 3.0 * M_PI / 180.0, Vector3(0.01, -0.01, 0.005)), kPixelStd,
      HandEyeOptions());
  EXPECT_TRUE(result.converged) << result.termination;
  EXPECT_GT(result.initial_rms_px, 5.0);
  EXPECT_LT(result.rms_px, 1e-6);
  EXPECT_EQ(result.num_unknowns, 21);
  EXPECT_EQ(result.information_rank, 21);
  EXPECT_TRUE(result.observable());
  EXPECT_LT((result.X_EC.translation() - scene.X_EC().translation()).norm(), 1e-9);
  EXPECT_LT(RotationAngleBetween(result.X_EC.linear(), scene.X_EC().linear()), 1e-9);
  EXPECT_LT((result.points_O - scene.points_O()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((result.X_BO.translation() - scene.X_BO().translation()).norm(), 1e-9);
  // Its covariance at the truth is the hand-eye Cramér-Rao bound.
  const HandEyeBound bound = BoundAt(scene, views);
  ASSERT_TRUE(bound.analysis.full_rank());
  EXPECT_TRUE(result.X_EC_covariance.isApprox(bound.X_EC_covariance, 1e-6));
  EXPECT_TRUE(result.X_EC_translation_std.isApprox(bound.X_EC_translation_std, 1e-6));
  EXPECT_TRUE(result.X_EC_rotation_std.isApprox(bound.X_EC_rotation_std, 1e-6));
  EXPECT_TRUE(result.model_std.isApprox(bound.model_std, 1e-6));
}

TEST(BundleAdjustmentHandEyeTest, ConeReportsTheScaleGaugeWithoutThrowing) {
  const SyntheticScene scene;
  HandEyeExcitationOptions cone;
  cone.roll_amplitude = 20.0 * M_PI / 180.0;
  const std::vector<View> views = ExcitationViews(scene, cone, 150);
  const BundleAdjustmentResult result =
      AdjustBundle(scene.camera(), PaperLayout(), OffX_EC(scene.X_EC()), views,
                   PerturbedPoints(scene, 0.002), scene.X_BO(), kPixelStd, HandEyeOptions());
  EXPECT_LT(result.rms_px, 1e-6) << result.termination;  // a whole family fits exactly
  EXPECT_FALSE(result.observable());
  EXPECT_EQ(result.information_rank, 20);
  ASSERT_EQ(result.null_directions.size(), 1u);
  EXPECT_EQ(HandEyeUnknownNames(PaperLayout())[result.null_directions[0].pivot], "X_EC.t_z[C]");
  EXPECT_EQ(result.model_covariance.size(), 0);
  EXPECT_EQ(result.model_std.size(), 0);
  EXPECT_TRUE(std::isnan(result.X_EC_covariance(0, 0)));
  // The model-only call on the same views still has X_EC to fix the scale.
  EXPECT_TRUE(AdjustBundle(scene.camera(), PaperLayout(), scene.X_EC(), views, scene.points_O(),
                           scene.X_BO(), kPixelStd)
                  .observable());
}

TEST(BundleAdjustmentHandEyeTest, APriorOnTheAxialTranslationHoldsTheGauge) {
  const SyntheticScene scene;
  HandEyeExcitationOptions cone;
  cone.roll_amplitude = 20.0 * M_PI / 180.0;
  BundleAdjustmentOptions options = HandEyeOptions();
  const double inf = std::numeric_limits<double>::infinity();
  options.hand_eye_prior =
      HandEyePrior{scene.X_EC(), Vector3::Constant(inf), Vector3(inf, inf, 0.001)};
  const BundleAdjustmentResult result = AdjustBundle(
      scene.camera(), PaperLayout(), OffX_EC(scene.X_EC()), ExcitationViews(scene, cone, 150),
      PerturbedPoints(scene, 0.002), scene.X_BO(), kPixelStd, options);
  EXPECT_TRUE(result.converged) << result.termination;
  EXPECT_TRUE(result.observable());
  EXPECT_LT((result.X_EC.translation() - scene.X_EC().translation()).norm(), 1e-9);
  EXPECT_LT(RotationAngleBetween(result.X_EC.linear(), scene.X_EC().linear()), 1e-9);
  EXPECT_LT((result.points_O - scene.points_O()).cwiseAbs().maxCoeff(), 1e-9);
  // The axial std is the prior's, less what the pixels add (nothing along the gauge).
  EXPECT_NEAR(result.X_EC_translation_std.z(), 0.001, 1e-6);
}

TEST(BundleAdjustmentHandEyeTest, NormalisedXecErrorsUnderPixelNoiseAreChiSquare) {
  // e^T P^-1 e of X_EC's error (its perturbation from the truth) over trials: chi-square with
  // 6 dof per trial if the estimate is efficient and its covariance honest.
  const SyntheticScene scene;
  const std::vector<View> exact = ExcitationViews(scene, RichHandEyeExcitation(), 120);
  const HandEyePrior truth{scene.X_EC(), Vector3::Ones(), Vector3::Ones()};
  constexpr int kTrials = 40;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, kPixelStd);
  double sum_nees = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::vector<View> views = exact;
    for (View& view : views) {
      for (int j = 0; j < view.uv_px.cols(); ++j) view.uv_px.col(j) += Vector2(noise(rng), noise(rng));
    }
    const BundleAdjustmentResult result =
        AdjustBundle(scene.camera(), PaperLayout(), OffX_EC(scene.X_EC()), views,
                     PerturbedPoints(scene, 0.002), scene.X_BO(), kPixelStd, HandEyeOptions());
    ASSERT_TRUE(result.converged) << "trial " << trial << ": " << result.termination;
    ASSERT_TRUE(result.observable());
    const Vector6 e = HandEyePriorResidual(truth, result.X_EC, nullptr);
    sum_nees += e.dot(result.X_EC_covariance.ldlt().solve(e));
  }
  const double dof = 6.0 * kTrials;
  EXPECT_GT(sum_nees, ChiSquareQuantile(dof, -2.575829));
  EXPECT_LT(sum_nees, ChiSquareQuantile(dof, 2.575829));
}

TEST(BundleAdjustmentHandEyeTest, OptionsAndInputNameTheField) {
  BundleAdjustmentOptions options;
  options.hand_eye_prior = HandEyePrior{Pose::Identity(), Vector3::Ones(), Vector3::Ones()};
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] { options.Validate(); }),
                       "bundle adjustment options: hand_eye_prior: expected none without "
                       "estimate_hand_eye"));
  options.estimate_hand_eye = true;
  options.hand_eye_prior->rotation_std.y() = -1.0;
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] { options.Validate(); }),
                       "bundle adjustment options: hand_eye_prior.rotation_std[1]: expected a "
                       "std in (0, +inf] rad, received -1"));
  options = HandEyeOptions();
  options.rank_tolerance = 1.0;
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] { options.Validate(); }),
                       "rank_tolerance: expected a number in (0, 1), received 1"));
  const SyntheticScene scene;
  const std::vector<View> views = OrbitViews(scene, 8);
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] {
                         AdjustBundle(scene.camera(), PaperLayout(), scene.X_EC(),
                                      {views[0], views[1]}, scene.points_O(), scene.X_BO(),
                                      kPixelStd, HandEyeOptions());
                       }),
                       "expected at least 21 pixel residuals (9 model coordinates, 6 pose and 6 "
                       "hand-eye coordinates), received 20 from 10 found features in 2 views"));
}

class BundleAdjustmentInputTest : public ::testing::Test {
 protected:
  BundleAdjustmentResult Adjust(const std::vector<View>& views) const {
    return AdjustBundle(scene_.camera(), PaperLayout(), scene_.X_EC(), views, scene_.points_O(),
                        scene_.X_BO(), kPixelStd);
  }
  const SyntheticScene scene_;
  const std::vector<View> views_ = OrbitViews(scene_, 8);
};

TEST_F(BundleAdjustmentInputTest, RejectsNoViews) {
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] { Adjust({}); }),
                       "expected at least one view, received none"));
}

TEST_F(BundleAdjustmentInputTest, RejectsAViewWithoutPPositionsAndFlags) {
  std::vector<View> views = views_;
  views[2].uv_px = views[2].uv_px.leftCols(4).eval();
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] { Adjust(views); }),
                       "view 2 (utime 66666): expected 5 pixel positions and 5 found flags, "
                       "received 4 and 5"));
  views = views_;
  views[1].found.pop_back();
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] { Adjust(views); }), "received 5 and 4"));
}

TEST_F(BundleAdjustmentInputTest, RejectsNonFiniteInputs) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<View> views = views_;
  views[4].X_BE.translation().x() = nan;
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] { Adjust(views); }),
                       "view 4 (utime 133332) X_BE: expected a finite pose"));
  Eigen::Matrix3Xd points = scene_.points_O();
  points(1, 1) = nan;
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] {
                         AdjustBundle(scene_.camera(), PaperLayout(), scene_.X_EC(), views_, points,
                                      scene_.X_BO(), kPixelStd);
                       }),
                       "initial_points_O: expected 5 finite points, received 5 (not finite)"));
  Pose X_BO = scene_.X_BO();
  X_BO.linear()(0, 0) = nan;
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] {
                         AdjustBundle(scene_.camera(), PaperLayout(), scene_.X_EC(), views_,
                                      scene_.points_O(), X_BO, kPixelStd);
                       }),
                       "initial_X_BO: expected a finite pose"));
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] {
                         AdjustBundle(scene_.camera(), PaperLayout(), X_BO, views_,
                                      scene_.points_O(), scene_.X_BO(), kPixelStd);
                       }),
                       "X_EC: expected a finite pose"));
}

TEST_F(BundleAdjustmentInputTest, RejectsANonPositivePixelStd) {
  for (const double pixel_std : {0.0, -0.5, std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] {
                           AdjustBundle(scene_.camera(), PaperLayout(), scene_.X_EC(), views_,
                                        scene_.points_O(), scene_.X_BO(), pixel_std);
                         }),
                         "pixel_std: expected a finite number > 0"));
  }
}

TEST_F(BundleAdjustmentInputTest, RejectsTooFewMeasurements) {
  // One view: 10 residuals for 9 model and 6 pose unknowns.
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] { Adjust({views_[0]}); }),
                       "expected at least 15 pixel residuals (9 model coordinates and 6 pose "
                       "coordinates), received 10 from 5 found features in 1 views"));
}

TEST_F(BundleAdjustmentInputTest, RejectsASingularNormalMatrix) {
  // Enough residuals, but the same view twice has no parallax to fix the model's depth.
  EXPECT_TRUE(Contains(ErrorOf<std::domain_error>([&] {
                         Adjust({views_[0], views_[0]});
                       }),
                       "normal matrix is singular"));
}

TEST_F(BundleAdjustmentInputTest, RejectsAStartBehindACamera) {
  const Pose behind = scene_.X_BO() * MakePose(Matrix3::Identity(), Vector3(0.0, 0.0, 1.0));
  EXPECT_TRUE(Contains(ErrorOf<std::domain_error>([&] {
                         AdjustBundle(scene_.camera(), PaperLayout(), scene_.X_EC(), views_,
                                      scene_.points_O(), behind, kPixelStd);
                       }),
                       "expected every measured point in front of its camera at the start"));
}

TEST(BundleAdjustmentOptionsTest, ValidateNamesTheField) {
  BundleAdjustmentOptions options;
  options.max_iterations = 0;
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] { options.Validate(); }),
                       "max_iterations: expected an integer >= 1, received 0"));
  options = {};
  options.initial_lambda = 0.0;
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] { options.Validate(); }),
                       "initial_lambda: expected a finite number > 0, received 0"));
  options = {};
  options.step_tolerance = -1.0;
  EXPECT_TRUE(Contains(ErrorOf<std::invalid_argument>([&] { options.Validate(); }),
                       "step_tolerance: expected a finite number >= 0, received -1"));
}

}  // namespace
}  // namespace pbvs
