#include "calibration/hand_eye.h"

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "calibration/board_pose.h"
#include "config/camera_config.h"
#include "config/yaml_reader.h"
#include "test_support/config_test_support.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ExpectThrowWithMessage;

Pose TrueXec() { return MakePose(Eigen::AngleAxisd(1.5, Vector3(0.1, 0.2, 1.0).normalized()).toRotationMatrix(), Vector3(0.004, 0.047, 0.028)); }
Pose BoardInBase() { return MakePose(Eigen::AngleAxisd(0.2, Vector3::UnitZ()).toRotationMatrix(), Vector3(0.35, -0.07, 0.015)); }

// Flange poses above the board, rotated about `axes` (random unit axes if empty) by up to
// 30 deg; X_CO from the truth, plus Gaussian noise of pixel-like size if noise > 0.
std::vector<HandEyeSample> Samples(int count, const std::vector<Vector3>& axes, double noise) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> angle(-0.5, 0.5), unit(-1.0, 1.0), shift(-0.05, 0.05);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<HandEyeSample> samples;
  for (int i = 0; i < count; ++i) {
    const Vector3 axis = axes.empty() ? Vector3(unit(rng), unit(rng), unit(rng)).normalized()
                                      : axes[static_cast<size_t>(i) % axes.size()];
    const Matrix3 R = Eigen::AngleAxisd(M_PI, Vector3::UnitX()).toRotationMatrix() *
                      Eigen::AngleAxisd(angle(rng), axis).toRotationMatrix();
    const Pose X_BE = MakePose(R, Vector3(0.35 + shift(rng), -0.07 + shift(rng), 0.3 + shift(rng)));
    Pose X_CO = (X_BE * TrueXec()).inverse() * BoardInBase();
    if (noise > 0.0) {
      const Vector3 w(gauss(rng), gauss(rng), gauss(rng));
      X_CO = MakePose(X_CO.linear() * Eigen::AngleAxisd(noise * w.norm(), w.normalized()).toRotationMatrix(),
                      X_CO.translation() + 0.3 * noise * Vector3(gauss(rng), gauss(rng), gauss(rng)));
    }
    samples.push_back({X_BE, X_CO, "sample " + std::to_string(i), {}});
  }
  return samples;
}

CalibrationBoard Board() { return ParseBoardSpec("chessboard:9x6:0.009"); }

// Samples(count, {}, 0) with the board's points projected with the truth and Gaussian noise
// of noise_px added, and X_CO from solvePnP on them, as the collector has them.
std::vector<HandEyeSample> PixelSamples(int count, double noise_px, uint32_t seed = 5) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const PinholeCamera camera{CameraIntrinsics{}};
  const Eigen::Matrix3Xd points_O = Board().Points();
  std::vector<HandEyeSample> samples = Samples(count, {}, 0.0);
  for (HandEyeSample& s : samples) {
    for (int k = 0; k < points_O.cols(); ++k) {
      s.points.push_back(camera.Project(s.X_CO * Vector3(points_O.col(k))) +
                         noise_px * Vector2(gauss(rng), gauss(rng)));
    }
    s.X_CO = EstimateBoardPose(s.points, Board(), camera.intrinsics()).value().X_CO;
  }
  return samples;
}

TEST(HandEyeTest, ExactSamplesGiveTheExactXec) {
  const HandEyeResult result = CalibrateHandEye(Samples(10, {}, 0.0), HandEyeOptions{});
  EXPECT_LT(test::TranslationError(result.X_EC, TrueXec()), 1e-7);
  EXPECT_LT(test::RotationError(result.X_EC, TrueXec()), 1e-7);
  EXPECT_LT(result.position_rms, 1e-7);
  EXPECT_GT(result.axis_spread_deg, 30.0);
  const std::string report = HandEyeReport(result, Samples(10, {}, 0.0));
  EXPECT_NE(report.find("X_EC: translation [0.0040, 0.0470, 0.0280]"), std::string::npos) << report;
}

TEST(HandEyeTest, NoisySamplesGiveResidualsOfTheNoiseAndAnXecNearTheTruth) {
  // About 1.6 mrad and 0.5 mm of pose noise per sample (per-axis 1 mrad, 0.3 mm), about what
  // PnP on a 9 x 6 board gives at 0.3 m. The relative motions are under 1 rad, so X_EC comes
  // back within a few times that, not better.
  const HandEyeResult result = CalibrateHandEye(Samples(20, {}, 1e-3), HandEyeOptions{});
  EXPECT_LT(test::TranslationError(result.X_EC, TrueXec()), 5e-3);
  EXPECT_LT(test::RotationError(result.X_EC, TrueXec()), 5e-3);
  EXPECT_GT(result.position_rms, 1e-5);
  EXPECT_LT(result.position_rms, 3e-3);
}

TEST(HandEyeTest, TooFewSamplesOrParallelAxesAreRefused) {
  ExpectThrowWithMessage<CalibrationRefused>(
      [] { CalibrateHandEye(Samples(5, {}, 0.0), HandEyeOptions{}); },
      {"expected at least 8 samples", "received 5"});
  // Every rotation about the flange's own z (the roll joint alone): the axes are parallel.
  ExpectThrowWithMessage<CalibrationRefused>(
      [] { CalibrateHandEye(Samples(10, {Vector3::UnitZ()}, 0.0), HandEyeOptions{}); },
      {"rotation axes are nearly parallel", "tilt as well as roll"});
}

TEST(HandEyeTest, RefinedExactSamplesGiveTheExactXecAndItsStd) {
  const std::vector<HandEyeSample> samples = PixelSamples(10, 0.0);
  const HandEyeResult result = CalibrateHandEye(samples, Board(), CameraIntrinsics{}, HandEyeOptions{});
  ASSERT_TRUE(result.refinement.has_value());
  EXPECT_TRUE(result.refinement->converged) << result.refinement->termination;
  EXPECT_LT(test::TranslationError(result.X_EC, TrueXec()), 1e-9);
  EXPECT_LT(test::RotationError(result.X_EC, TrueXec()), 1e-9);
  EXPECT_LT(result.position_rms, 1e-7);  // solvePnP's X_CO, good to about 1e-9 m here
  const std::string report = HandEyeReport(result, samples);
  for (const char* line : {"X_EC std (1 sigma", "refined on 540 points", "visp AX = XB start",
                           "| reprojection RMS (px) |"}) {
    EXPECT_NE(report.find(line), std::string::npos) << line << "\n" << report;
  }
}

// At 0.5 px the refinement is the maximum-likelihood X_EC; AX = XB on the PnP poses is
// several times worse (docs/RESULTS.md "The hardware path" on the arm's planned views).
TEST(HandEyeTest, RefinementBeatsAxXbAtHalfAPixel) {
  double refined = 0.0, initial = 0.0, refined_angle = 0.0, initial_angle = 0.0;
  for (uint32_t trial = 0; trial < 20; ++trial) {
    const HandEyeResult r = CalibrateHandEye(PixelSamples(10, 0.5, 20 + trial), Board(),
                                             CameraIntrinsics{}, HandEyeOptions{});
    refined += std::pow(test::TranslationError(r.X_EC, TrueXec()), 2);
    initial += std::pow(test::TranslationError(r.initial_X_EC, TrueXec()), 2);
    refined_angle += std::pow(test::RotationError(r.X_EC, TrueXec()), 2);
    initial_angle += std::pow(test::RotationError(r.initial_X_EC, TrueXec()), 2);
  }
  EXPECT_LT(std::sqrt(refined), 0.5 * std::sqrt(initial));
  EXPECT_LT(std::sqrt(refined_angle), 0.5 * std::sqrt(initial_angle));
}

TEST(HandEyeTest, RefinementWithoutEverySamplesPointsIsRefused) {
  std::vector<HandEyeSample> samples = PixelSamples(10, 0.0);
  samples[3].points.clear();
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { CalibrateHandEye(samples, Board(), CameraIntrinsics{}, HandEyeOptions{}); },
      {"hand-eye sample 3 (sample 3)", "expected the board's 54 points", "received 0"});
  HandEyeOptions no_refine;
  no_refine.refine = false;
  const HandEyeResult r = CalibrateHandEye(samples, Board(), CameraIntrinsics{}, no_refine);
  EXPECT_FALSE(r.refinement.has_value());
  EXPECT_NE(HandEyeReport(r, samples).find("not refined"), std::string::npos);
}

TEST(HandEyeTest, SolversHaveNamesAndAWrongNameIsRefused) {
  for (const HandEyeSolver solver : AllHandEyeSolvers()) {
    EXPECT_EQ(ParseHandEyeSolver(HandEyeSolverName(solver)), solver);
  }
  EXPECT_EQ(AllHandEyeSolvers().size(), 8u);
  ExpectThrowWithMessage<std::invalid_argument>(
      [] { ParseHandEyeSolver("tsay"); }, {"--solver: expected one of visp, tsai, park", "received 'tsay'"});
}

TEST(HandEyeTest, CameraYamlGetsTheNewXecAndKeepsTheRest) {
  std::ifstream in(test::SourceConfigDir() + "/camera.yaml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string updated = ReplaceCameraYamlXec(text.str(), TrueXec(), "pbvs_calibrate_hand_eye test");
  EXPECT_NE(updated.find("# Wrist camera: intrinsics"), std::string::npos);  // comments kept
  EXPECT_NE(updated.find("pixel_noise_std: 0.5"), std::string::npos);
  const test::TempDir dir;
  const CameraConfig config = LoadCameraConfig(dir.Write("camera.yaml", updated));
  EXPECT_LT(test::TranslationError(config.X_EC, TrueXec()), 1e-8);
  EXPECT_LT(test::RotationError(config.X_EC, TrueXec()), 1e-7);
  EXPECT_EQ(config.intrinsics.px, 800.0);
  // An inline mapping is replaced too; a file without X_EC is refused.
  const std::string inline_yaml =
      "intrinsics: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}\n"
      "X_EC: {translation: [0, 0, 0], rpy: [0, 0, 0]}\n"
      "pixel_noise_std: 0.5\n";
  const CameraConfig inline_config =
      LoadCameraConfig(dir.Write("inline.yaml", ReplaceCameraYamlXec(inline_yaml, TrueXec(), "x")));
  EXPECT_LT(test::TranslationError(inline_config.X_EC, TrueXec()), 1e-8);
  ExpectThrowWithMessage<std::invalid_argument>(
      [] { ReplaceCameraYamlXec("intrinsics: {}\n", TrueXec(), "x"); }, {"expected a top-level X_EC"});
}

TEST(HandEyeTest, TheVispEmcFileHoldsThePoseVector) {
  const test::TempDir dir;
  const std::string path = (dir.path() / "eMc.yaml").string();
  WriteVispEmc(TrueXec(), path);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("0.047"), std::string::npos) << text.str();
}

}  // namespace
}  // namespace pbvs
