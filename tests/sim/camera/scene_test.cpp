#include "sim/camera/scene.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "sim/camera/apriltag_texture.h"
#include "geometry/roll_pitch_yaw.h"
#include "image_test_support.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ExpectThrowWithMessage;

TargetSceneOptions PaperScene() {
  return LoadCameraSimConfig(test::ShippedCameraSimConfig()).scene;
}

TEST(SceneTest, EachFeatureGetsAPlatePostAndDotCentredOnIt) {
  const TargetSceneOptions options = PaperScene();
  const RenderScene scene = BuildTargetScene(options);
  const int p = static_cast<int>(options.target.labels.size());
  // Per feature: 6 plate faces, 4 post faces, 1 disc; the plain table is the clear colour.
  ASSERT_EQ(static_cast<int>(scene.meshes.size()), 11 * p);
  EXPECT_TRUE(scene.quads.empty());
  EXPECT_DOUBLE_EQ(scene.background_gray,
                   ShadeFace(options.appearance, options.appearance.table_gray,
                             Vector3::UnitZ()));
  const Vector3 z_O = options.X_BO.linear().col(2);
  for (int j = 0; j < p; ++j) {
    const FlatMesh& disc = scene.meshes[11 * j + 10];
    const Vector3 p_B = options.X_BO * Vector3(options.target.points_O.col(j));
    Vector3 mean = Vector3::Zero();
    double max_radius = 0.0;
    for (const Vector3& vertex : disc.vertices_W) {
      mean += vertex;
      EXPECT_NEAR((vertex - p_B).dot(z_O), 0.0, 1e-12);  // in the plane through the feature
      max_radius = std::max(max_radius, (vertex - p_B).norm());
    }
    mean /= static_cast<double>(disc.vertices_W.size());
    EXPECT_LT((mean - p_B).norm(), 1e-12);
    EXPECT_GT(max_radius, 0.5 * options.target.dot_diameters[j]);  // area-corrected polygon
    EXPECT_LT(max_radius, 0.5 * options.target.dot_diameters[j] * 1.001);
    // Posts reach the table.
    const FlatMesh& post_side = scene.meshes[11 * j + 6];
    double lowest = 1e9;
    for (const Vector3& vertex : post_side.vertices_W) lowest = std::min(lowest, vertex.z());
    EXPECT_DOUBLE_EQ(lowest, options.table_height);
  }
}

TEST(SceneTest, TexturedTableAndAprilTagsAreQuads) {
  TargetSceneOptions options = PaperScene();
  options.mode = MarkerMode::kAprilTag;
  options.appearance.table_texture_contrast = 0.05;
  const RenderScene scene = BuildTargetScene(options);
  const int p = static_cast<int>(options.target.labels.size());
  ASSERT_EQ(static_cast<int>(scene.quads.size()), 1 + p);
  ASSERT_EQ(static_cast<int>(scene.textures.size()), 1 + p);
  EXPECT_EQ(static_cast<int>(scene.meshes.size()), 10 * p);
  for (int j = 0; j < p; ++j) {
    const TexturedQuad& tag = scene.quads[1 + j];
    const Vector3 p_B = options.X_BO * Vector3(options.target.points_O.col(j));
    const Vector3 centre =
        0.25 * (tag.corners_W[0] + tag.corners_W[1] + tag.corners_W[2] + tag.corners_W[3]);
    EXPECT_LT((centre - p_B).norm(), 1e-12);
    EXPECT_NEAR((tag.corners_W[1] - tag.corners_W[0]).norm(),
                AprilTagQuadSize(options.tag_size), 1e-12);
  }
  const GrayTexture& table = scene.textures[0];
  const auto [lo, hi] = std::minmax_element(table.pixels.begin(), table.pixels.end());
  EXPECT_GT(*hi - *lo, 5);   // faint...
  EXPECT_LT(*hi - *lo, 30);  // ...but there
}

TEST(SceneTest, RefusesOverlappingTagsNamingTheFeatures) {
  TargetSceneOptions options = PaperScene();
  options.mode = MarkerMode::kAprilTag;
  options.tag_size = 0.012;  // 15 mm with the white border, 16 mm plates
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { CheckPlateClearance(options); },
      {"features 1 and 2", "15.3 mm apart", "|dx| 3.2 mm", "|dy| 15.0 mm", "16.5 mm",
       "tag_size"});
  EXPECT_THROW(BuildTargetScene(options), std::invalid_argument);
  options.tag_size = 0.008;
  EXPECT_NO_THROW(CheckPlateClearance(options));
}

TEST(SceneTest, RefusesOverlappingDots) {
  TargetSceneOptions options = PaperScene();
  options.target.dot_diameters[2] = 0.03;  // feature 3: a 45 mm plate
  ExpectThrowWithMessage<std::invalid_argument>([&] { CheckPlateClearance(options); },
                                                {"features 2 and 3", "dot_diameter"});
}

TEST(SceneTest, RefusesTargetsItCannotStand) {
  TargetSceneOptions options = PaperScene();
  TargetSceneOptions sideways = options;
  sideways.X_BO.linear() = RotationFromRpy(Vector3(0.0, 0.0, M_PI / 2.0 + 0.1));
  ExpectThrowWithMessage<std::invalid_argument>([&] { BuildTargetScene(sideways); },
                                                {"z_O within 60 deg of vertical"});
  TargetSceneOptions sunk = options;
  sunk.X_BO.translation().z() = 0.005;  // feature 2 (z_O = -11.7 mm) ends up in the table
  ExpectThrowWithMessage<std::invalid_argument>([&] { BuildTargetScene(sunk); },
                                                {"feature 2", "into the table"});
  TargetSceneOptions bad_id = options;
  bad_id.mode = MarkerMode::kAprilTag;
  bad_id.target.labels[0] = 1000;
  ExpectThrowWithMessage<std::invalid_argument>([&] { BuildTargetScene(bad_id); },
                                                {"tag36h11 ID", "1000"});
}

TEST(SceneTest, ShadingIsAmbientPlusLambert) {
  SceneAppearance look;
  look.ambient = 0.6;
  look.diffuse = 0.4;
  look.light_direction_B = Vector3(0.0, 0.0, 2.0);
  EXPECT_DOUBLE_EQ(ShadeFace(look, 0.5, Vector3::UnitZ()), 0.5);
  EXPECT_DOUBLE_EQ(ShadeFace(look, 0.5, Vector3::UnitX()), 0.3);
  EXPECT_DOUBLE_EQ(ShadeFace(look, 0.5, -Vector3::UnitZ()), 0.3);
  look.diffuse = 0.5;
  EXPECT_THROW(look.Validate(), std::invalid_argument);
}

TEST(SceneTest, ParsesMarkerModes) {
  EXPECT_EQ(ParseMarkerMode("dots"), MarkerMode::kDots);
  EXPECT_EQ(ParseMarkerMode("apriltag"), MarkerMode::kAprilTag);
  EXPECT_EQ(MarkerModeName(MarkerMode::kAprilTag), "apriltag");
  EXPECT_EQ(ParseMarkerMode("chessboard"), MarkerMode::kChessboard);
  EXPECT_EQ(MarkerModeName(MarkerMode::kChessboard), "chessboard");
  EXPECT_THROW(ParseMarkerMode("blobs"), std::invalid_argument);
}

// Chessboard mode: one textured quad in the target's plane, (cols + 3) x (rows + 3) squares
// (the squares and a white margin), centred on X_BO's origin; its corners in O are centred.
TEST(SceneTest, TheChessboardIsOneQuadCentredOnTheTargetFrame) {
  TargetSceneOptions options = PaperScene();
  options.mode = MarkerMode::kChessboard;
  options.board_cols = 9;
  options.board_rows = 6;
  options.board_square = 0.01;
  const RenderScene scene = BuildTargetScene(options);
  ASSERT_EQ(scene.quads.size(), 1u);
  ASSERT_EQ(scene.textures.size(), 1u);
  EXPECT_EQ(scene.textures[0].width, 12 * 8);
  EXPECT_EQ(scene.textures[0].height, 9 * 8);
  Vector3 centre = Vector3::Zero();
  for (const Vector3& c : scene.quads[0].corners_W) centre += 0.25 * c;
  EXPECT_LT((centre - options.X_BO.translation()).norm(), 1e-12);
  EXPECT_NEAR((scene.quads[0].corners_W[1] - scene.quads[0].corners_W[0]).norm(), 0.12, 1e-12);
  const Eigen::Matrix3Xd corners = ChessboardCorners_O(options);
  ASSERT_EQ(corners.cols(), 54);
  EXPECT_LT(corners.rowwise().mean().norm(), 1e-15);
  EXPECT_NEAR(corners(0, 1) - corners(0, 0), 0.01, 1e-15);
  options.board_cols = 1;
  EXPECT_THROW(BuildTargetScene(options), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
