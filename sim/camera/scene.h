#pragma once
// The camera sim's world, built once into a RenderScene in the robot base frame B: a table
// top at z_B = table_height and the target on it. Each feature of the target config stands
// on a light-grey post (vertical, from the table) carrying a square plate whose top faces
// +z_O, and on the plate the feature's marker, centred exactly on the feature point:
//   - dots mode: a dark disc of the feature's dot_diameter (distinct sizes let a blob
//     tracker tell the dots apart);
//   - AprilTag mode: a tag36h11 tag with ID = the feature's label, its black square
//     tag_size across (ViSP's convention), white border included, x_O to the tag's right and
//     +y_O to its top.
// The plate top sits a hair below the marker so the two never z-fight, and the marker's
// true position is the feature point itself. Faces are flat-shaded once here (ambient + one
// directional light fixed in B), so each face and in particular each dot is uniform.
// With an untextured table the table is the clear colour, not geometry: nothing lies below
// it, and not rasterising a full-screen plane halves the render time.

#include <string>
#include <vector>

#include "sim/camera/render_scene.h"
#include "config/target_config.h"
#include "geometry/pose.h"

namespace pbvs {

// kChessboard: instead of the target, a calibration chessboard lying in the target's plane,
// centred on X_BO's origin (pbvs_calibrate_camera's test scene): board_cols x board_rows
// inner corners board_square apart, inner corner (i, j) at O + board_square (i - (cols-1)/2,
// j - (rows-1)/2, 0), with a white margin of one square around the squares.
enum class MarkerMode { kDots, kAprilTag, kChessboard };

// "dots" / "apriltag" / "chessboard" and back; ParseMarkerMode throws std::invalid_argument otherwise.
MarkerMode ParseMarkerMode(const std::string& text);
std::string MarkerModeName(MarkerMode mode);

// Albedos are grey levels in [0, 1]; shade = albedo * (ambient + diffuse * max(0, n . l)).
struct SceneAppearance {
  double table_gray = 0.5;
  // Relative amplitude of a faint smooth texture on the table, in [0, 0.5]. 0 keeps the
  // table plain (and the render fast: no table geometry).
  double table_texture_contrast = 0.0;
  double table_texture_period = 0.2;  // m, the texture's repeat length
  double post_gray = 0.7;
  double plate_gray = 0.85;
  double dot_gray = 0.06;        // kept off 0 so sensor noise is not clipped at black
  double tag_black_gray = 0.06;
  double tag_white_gray = 0.92;
  double plate_scale = 1.5;       // dots mode: plate side / dot diameter, >= 1.1
  double tag_plate_margin = 0.0005;  // m, AprilTag mode: plate beyond the tag's white border
  double plate_thickness = 0.002;  // m
  double post_scale = 0.6;        // post side / plate side, in (0, 1]
  double min_clearance = 0.0005;  // m, gap required between two plates (CheckPlateClearance)
  double ambient = 0.7;
  double diffuse = 0.3;
  Vector3 light_direction_B = Vector3(0.3, 0.2, 1.0);  // towards the light; normalised on use
  int disc_segments = 96;         // polygon sides of a dot, >= 16
  // Throws std::invalid_argument naming the field.
  void Validate() const;
};

struct TargetSceneOptions {
  TargetConfig target;
  Pose X_BO = Pose::Identity();  // target frame O in the base B
  double table_height = 0.0;     // m, z_B of the table top
  MarkerMode mode = MarkerMode::kDots;
  double tag_size = 0.008;       // m, edge of a tag's black square (AprilTag mode)
  int board_cols = 9;            // chessboard mode: inner corners along x_O
  int board_rows = 6;            // ... along y_O
  double board_square = 0.009;   // m
  SceneAppearance appearance;
};

// Side (m) of the square plate under each feature, in target-config order.
std::vector<double> PlateSizes(const TargetSceneOptions& options);

// Throws std::invalid_argument if two plates (with their tags or dots) would overlap in the
// render: seen along z_O they are squares aligned with x_O and y_O, so they are apart only if
// their centres differ by at least half their sizes plus min_clearance along x_O or y_O. The
// message names both features, their distance and the separation they need.
void CheckPlateClearance(const TargetSceneOptions& options);

// The scene, in B. Runs CheckPlateClearance and also throws std::invalid_argument if z_O
// points sideways or down (the posts hold the plates from below), a plate would reach into
// the table, or (AprilTag mode) a label is not a tag36h11 ID.
RenderScene BuildTargetScene(const TargetSceneOptions& options);

// Chessboard mode: the inner corners in O (3 x cols*rows, row by row along x_O, as OpenCV's
// findChessboardCorners orders them for a board seen the right way round).
Eigen::Matrix3Xd ChessboardCorners_O(const TargetSceneOptions& options);

// The shade of a face with outward normal n_B (unit) and albedo in [0, 1].
double ShadeFace(const SceneAppearance& appearance, double albedo, const Vector3& n_B);

}  // namespace pbvs
