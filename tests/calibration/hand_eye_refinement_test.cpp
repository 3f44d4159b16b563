#include "calibration/hand_eye_refinement.h"

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "calibration/calibration_board.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ExpectThrowWithMessage;

constexpr double kDeg = M_PI / 180.0;

Pose TrueXec() {
  return MakePose(Eigen::AngleAxisd(1.5, Vector3(0.1, 0.2, 1.0).normalized()).toRotationMatrix(),
                  Vector3(0.004, 0.047, 0.028));
}
// The board's origin corner near the flange's axis when the flange is above it.
Pose TrueXbo() {
  return MakePose(Eigen::AngleAxisd(0.2, Vector3::UnitZ()).toRotationMatrix(), Vector3(0.31, -0.12, 0.015));
}

Eigen::Matrix3Xd BoardPoints() { return ParseBoardSpec("chessboard:9x6:0.009").Points(); }

// `count` flange poses 0.25-0.35 m above the board, pointing down and tilted about random
// axes by up to 0.5 rad; the board's points projected with the truth, plus Gaussian noise
// of `noise_px` per coordinate.
std::vector<HandEyeView> Views(int count, double noise_px, uint32_t seed = 3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-0.5, 0.5), unit(-1.0, 1.0), shift(-0.05, 0.05);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const PinholeCamera camera{CameraIntrinsics{}};
  const Eigen::Matrix3Xd points_O = BoardPoints();
  std::vector<HandEyeView> views;
  for (int i = 0; i < count; ++i) {
    const Vector3 axis = Vector3(unit(rng), unit(rng), unit(rng)).normalized();
    const Matrix3 R = Eigen::AngleAxisd(M_PI, Vector3::UnitX()).toRotationMatrix() *
                      Eigen::AngleAxisd(angle(rng), axis).toRotationMatrix();
    HandEyeView view{MakePose(R, Vector3(0.35 + shift(rng), -0.07 + shift(rng), 0.3 + shift(rng))), {}};
    const Pose X_CO = (view.X_BE * TrueXec()).inverse() * TrueXbo();
    for (int k = 0; k < points_O.cols(); ++k) {
      view.uv_px.push_back(camera.Project(X_CO * Vector3(points_O.col(k))) +
                           noise_px * Vector2(gauss(rng), gauss(rng)));
    }
    views.push_back(view);
  }
  return views;
}

HandEyeDelta Delta(double angle_rad, double position_m, const Vector3& axis, const Vector3& shift) {
  HandEyeDelta d;
  d << angle_rad * axis.normalized(), position_m * shift.normalized();
  return d;
}

TEST(HandEyeRefinementTest, JacobianMatchesFiniteDifferences) {
  const PinholeCamera camera{CameraIntrinsics{}};
  const std::vector<HandEyeView> views = Views(3, 0.0);
  const Eigen::Matrix3Xd points_O = BoardPoints();
  for (const HandEyeView& view : views) {
    for (const int k : {0, 23, 53}) {
      const Vector3 p_O = points_O.col(k);
      Eigen::Matrix<double, 2, 12> J;
      PredictHandEyePixel(camera, view.X_BE, TrueXec(), TrueXbo(), p_O, &J);
      const Eigen::MatrixXd numeric = test::NumericalJacobian(
          [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
            return PredictHandEyePixel(camera, view.X_BE, PerturbHandEyePose(TrueXec(), x.head<6>()),
                                       PerturbHandEyePose(TrueXbo(), x.tail<6>()), p_O);
          },
          Eigen::VectorXd::Zero(12), 1e-6);
      // Up to about 3000 px per rad or m: central differences are good to ~1e-6 of that.
      EXPECT_LT((numeric - J).cwiseAbs().maxCoeff(), 1e-5 * J.cwiseAbs().maxCoeff())
          << "point " << k << "\nnumeric\n" << numeric << "\nanalytic\n" << J;
    }
  }
}

TEST(HandEyeRefinementTest, ExactPointsGiveTheExactXecFromAStartFiveMmAndTwoDegOff) {
  const Pose start_X_EC = PerturbHandEyePose(
      TrueXec(), Delta(2.0 * kDeg, 0.005, Vector3(1, -2, 0.5), Vector3(-1, 1, 2)));
  const Pose start_X_BO = PerturbHandEyePose(
      TrueXbo(), Delta(1.0 * kDeg, 0.003, Vector3(0.3, 1, -1), Vector3(2, 1, 0)));
  ASSERT_NEAR(test::TranslationError(start_X_EC, TrueXec()), 0.005, 1e-12);
  const HandEyeRefinement r = RefineHandEye(CameraIntrinsics{}, BoardPoints(), Views(10, 0.0),
                                            start_X_EC, start_X_BO);
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_LT(test::TranslationError(r.X_EC, TrueXec()), 1e-9) << r.termination;
  EXPECT_LT(test::RotationError(r.X_EC, TrueXec()), 1e-9) << r.termination;
  EXPECT_LT(test::TranslationError(r.X_BO, TrueXbo()), 1e-9);
  EXPECT_GT(r.initial_rms_px, 5.0);
  EXPECT_LT(r.rms_px, 1e-8);
  EXPECT_EQ(r.num_points, 10 * 54);
  EXPECT_EQ(r.view_rms_px.size(), 10u);
}

// The reported std is the error the refinement makes: over 100 trials at 0.5 px, the RMS
// of the errors' norms against the median reported 1-sigma norm (sqrt of the trace).
TEST(HandEyeRefinementTest, ReportedStdIsTheErrorMadeUnderPixelNoise) {
  double sq_position = 0.0, sq_angle = 0.0, std_position = 0.0, std_angle = 0.0;
  const int trials = 100;
  for (int t = 0; t < trials; ++t) {
    std::vector<HandEyeView> views = Views(10, 0.5, 100 + static_cast<uint32_t>(t));
    const HandEyeRefinement r = RefineHandEye(CameraIntrinsics{}, BoardPoints(), views,
                                              TrueXec(), TrueXbo());
    ASSERT_TRUE(r.converged) << r.termination;
    EXPECT_NEAR(r.pixel_std, 0.5, 0.05);
    sq_position += std::pow(test::TranslationError(r.X_EC, TrueXec()), 2) / trials;
    sq_angle += std::pow(test::RotationError(r.X_EC, TrueXec()), 2) / trials;
    std_position += r.position_std_norm / trials;
    std_angle += r.angle_std_norm / trials;
  }
  // 100 trials: the RMS is good to about 7 % (chi-square with 300 degrees of freedom).
  EXPECT_NEAR(std::sqrt(sq_position) / std_position, 1.0, 0.2);
  EXPECT_NEAR(std::sqrt(sq_angle) / std_angle, 1.0, 0.2);
}

TEST(HandEyeRefinementTest, BadInputIsRefusedNamingIt) {
  const CameraIntrinsics intrinsics;
  const Eigen::Matrix3Xd points = BoardPoints();
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { RefineHandEye(intrinsics, points, {}, TrueXec(), TrueXbo()); },
      {"expected at least one view, received none"});
  std::vector<HandEyeView> short_view = Views(3, 0.0);
  short_view[1].uv_px.pop_back();
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { RefineHandEye(intrinsics, points, short_view, TrueXec(), TrueXbo()); },
      {"view 1", "expected 54 board points, received 53"});
  std::vector<HandEyeView> nan_view = Views(3, 0.0);
  nan_view[2].uv_px[4].x() = std::nan("");
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { RefineHandEye(intrinsics, points, nan_view, TrueXec(), TrueXbo()); },
      {"view 2", "expected finite pixel positions"});
  Pose sheared = TrueXec();
  sheared.linear()(0, 1) += 0.1;
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { RefineHandEye(intrinsics, points, Views(3, 0.0), sheared, TrueXbo()); },
      {"initial X_EC rotation"});
  // The board behind the camera at the start.
  const Pose behind = TrueXbo() * MakePose(Matrix3::Identity(), Vector3(0, 0, 1.0));
  ExpectThrowWithMessage<std::domain_error>(
      [&] { RefineHandEye(intrinsics, points, Views(3, 0.0), TrueXec(), behind); },
      {"in front of its camera at the start"});
  // One view cannot tell X_EC from X_BO.
  ExpectThrowWithMessage<std::domain_error>(
      [&] { RefineHandEye(intrinsics, points, Views(1, 0.0), TrueXec(), TrueXbo()); },
      {"normal matrix is singular"});
  HandEyeRefinementOptions options;
  options.max_iterations = 0;
  ExpectThrowWithMessage<std::invalid_argument>([&] { options.Validate(); },
                                                {"max_iterations: expected an integer >= 1, received 0"});
  options = {};
  options.pixel_std = -1.0;
  ExpectThrowWithMessage<std::invalid_argument>([&] { options.Validate(); }, {"pixel_std", "received -1"});
  options = {};
  options.initial_lambda = 0.0;
  ExpectThrowWithMessage<std::invalid_argument>([&] { options.Validate(); }, {"initial_lambda"});
}

}  // namespace
}  // namespace pbvs
