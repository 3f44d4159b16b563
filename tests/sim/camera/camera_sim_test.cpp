#include "sim/camera/camera_sim.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

#include "image_test_support.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::FindDarkBlobs;
using test::NearestBlob;

CameraSimConfig NoiseFreeConfig() {
  CameraSimConfig config = LoadCameraSimConfig(test::ShippedCameraSimConfig());
  config.sensor.noise_std = 0.0;
  return config;
}

TEST(CameraSimTest, TruthFollowsTheKinematics) {
  const CameraSimConfig config = NoiseFreeConfig();
  CameraSim sim(config);
  const JointVector q = config.robot.home_position;
  const CameraFrame frame = sim.Capture(q, 1234567, 42);
  const Pose X_BE = sim.arm().ForwardKinematics(q);
  const Pose X_BC = X_BE * config.camera.X_EC;
  EXPECT_EQ(frame.image.utime, 1234567);
  EXPECT_EQ(frame.image.seq, 42);
  EXPECT_EQ(frame.truth.utime, 1234567);
  EXPECT_EQ(frame.truth.image_seq, 42);
  EXPECT_EQ(frame.image.width, 640);
  EXPECT_EQ(frame.image.height, 480);
  EXPECT_EQ(frame.image.pixels.size(), 640u * 480u);
  EXPECT_TRUE(frame.truth.X_BC.isApprox(X_BC, 1e-12));
  EXPECT_TRUE(frame.truth.X_EO.isApprox(X_BE.inverse() * config.scene.X_BO, 1e-12));
  EXPECT_EQ(frame.truth.labels, config.scene.target.labels);
  EXPECT_TRUE(frame.truth.points_O.isApprox(config.scene.target.points_O));
  const PinholeCamera camera(config.camera.intrinsics);
  for (int j = 0; j < 5; ++j) {
    const Vector3 p_C = X_BC.inverse() * config.scene.X_BO *
                        Vector3(config.scene.target.points_O.col(j));
    EXPECT_TRUE(frame.truth.uv.col(j).isApprox(camera.Project(p_C), 1e-12));
    EXPECT_TRUE(frame.truth.visible[j]) << "feature " << config.scene.target.labels[j];
  }
  EXPECT_THROW(sim.Capture(JointVector::Zero(3), 0, 0), std::invalid_argument);
  EXPECT_THROW(sim.Capture(q, -1, 0), std::invalid_argument);
}

TEST(CameraSimTest, FeaturesOutsideTheViewAreNotVisible) {
  const CameraSimConfig config = NoiseFreeConfig();
  const PinholeCamera camera(config.camera.intrinsics);
  // Camera 0.3 m above the target origin looking up: everything is behind it.
  const Pose X_BE = MakePose(Matrix3::Identity(), config.scene.X_BO.translation() +
                                                      Vector3(0.0, 0.0, 0.3));
  const SimTruth truth = ComputeViewTruth(camera, X_BE, Pose::Identity(), config.scene.X_BO,
                                          config.scene.target);
  for (int j = 0; j < 5; ++j) {
    EXPECT_FALSE(truth.visible[j]);
    EXPECT_TRUE(truth.uv.col(j).isZero());
  }
}

// The paper's target seen from the robot's home pose (camera ~0.26 m above it, looking
// straight down): five dark dots, inside the image, each centred on its true projection
// with the area of its projected disc.
TEST(CameraSimTest, PaperTargetFromHomeShowsFiveDotsOfTheRightSizes) {
  const CameraSimConfig config = NoiseFreeConfig();
  CameraSim sim(config);
  const CameraFrame frame = sim.Capture(config.robot.home_position, 0, 0);
  const SceneAppearance& look = config.scene.appearance;
  const Vector3 z_O = config.scene.X_BO.linear().col(2);
  const float plate = 255.0f * static_cast<float>(ShadeFace(look, look.plate_gray, z_O));
  const float dot = 255.0f * static_cast<float>(ShadeFace(look, look.dot_gray, z_O));
  const std::vector<test::Blob> blobs =
      FindDarkBlobs(test::ToFloat(frame.image), 0.5f * (plate + dot), plate, dot);
  ASSERT_EQ(blobs.size(), 5u);

  const Pose X_CO = frame.truth.X_BC.inverse() * config.scene.X_BO;
  const CameraIntrinsics& k = config.camera.intrinsics;
  std::vector<double> measured, expected;
  for (int j = 0; j < 5; ++j) {
    const Vector2 uv = frame.truth.uv.col(j);
    ASSERT_TRUE(frame.truth.visible[j]);
    const test::Blob* blob = NearestBlob(blobs, uv);
    ASSERT_NE(blob, nullptr);
    // Straight down onto horizontal discs: their images are circles about the projections.
    EXPECT_LT((blob->centroid - uv).norm(), 0.05) << "feature " << frame.truth.labels[j];
    const double depth = (X_CO * Vector3(config.scene.target.points_O.col(j))).z();
    const double radius = 0.5 * config.scene.target.dot_diameters[j];
    expected.push_back(M_PI * radius * radius * k.px * k.py / (depth * depth));
    measured.push_back(blob->area);
    EXPECT_NEAR(measured.back(), expected.back(), 0.01 * expected.back())
        << "feature " << frame.truth.labels[j];
    std::printf("feature %d: centroid error %.4f px, area %.1f px^2 (expected %.1f)\n",
                frame.truth.labels[j], (blob->centroid - uv).norm(), measured.back(),
                expected.back());
  }
  // Distinct areas, ranked as the projected discs rank (not necessarily as the diameters:
  // feature 3 stands 31 mm nearer the camera than the others).
  for (int a = 0; a < 5; ++a) {
    for (int b = a + 1; b < 5; ++b) {
      EXPECT_GT(std::abs(measured[a] - measured[b]), 0.01 * std::max(measured[a], measured[b]))
          << "features " << a + 1 << " and " << b + 1;
      EXPECT_EQ(measured[a] < measured[b], expected[a] < expected[b]);
    }
  }
}

// AprilTag mode: the apriltag detector (the library ViSP's vpDetectorAprilTag wraps, here
// with ViSP's defaults) finds every tag with its label as ID, centred on the true projection.
TEST(CameraSimTest, AprilTagModeRendersDetectableTagsOnTheFeatures) {
  for (double noise : {0.0, 2.0}) {
    CameraSimConfig config = NoiseFreeConfig();
    config.scene.mode = MarkerMode::kAprilTag;
    config.sensor.noise_std = noise;
    CameraSim sim(config);
    // Home, and a view from aside, lower, tilted by 4 deg and rolled by 17 deg.
    JointVector moved = config.robot.home_position;
    moved[0] += 0.03;
    moved[2] -= 0.05;
    moved[3] += 0.12;
    moved[4] += 0.3;
    for (const JointVector& q : {config.robot.home_position, moved}) {
      const CameraFrame frame = sim.Capture(q, 0, 0);
      for (int j = 0; j < frame.truth.uv.cols(); ++j) {
        ASSERT_TRUE(PinholeCamera(config.camera.intrinsics).IsInImage(frame.truth.uv.col(j), 40))
            << "feature " << frame.truth.labels[j] << " at " << frame.truth.uv.col(j).transpose();
      }
      const std::vector<test::TagDetection> detections = test::DetectTags36h11(frame.image);
      std::set<int> ids;
      for (const test::TagDetection& detection : detections) {
        ids.insert(detection.id);
        const auto it = std::find(frame.truth.labels.begin(), frame.truth.labels.end(),
                                  detection.id);
        ASSERT_NE(it, frame.truth.labels.end()) << "unexpected tag " << detection.id;
        const Vector2 uv = frame.truth.uv.col(it - frame.truth.labels.begin());
        EXPECT_EQ(detection.hamming, 0);
        const double error = (detection.centre - uv).norm();
        EXPECT_LT(error, 0.3) << "tag " << detection.id;
        std::printf("noise %.0f: tag %d centre error %.3f px\n", noise, detection.id, error);
      }
      EXPECT_EQ(ids, std::set<int>(frame.truth.labels.begin(), frame.truth.labels.end()));
      EXPECT_EQ(detections.size(), frame.truth.labels.size());
    }
  }
}

}  // namespace
}  // namespace pbvs
