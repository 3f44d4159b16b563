#include "sim/camera/camera_sim_config.h"

#include <sstream>
#include <stdexcept>

#include "config/target_config.h"
#include "geometry/roll_pitch_yaw.h"

namespace pbvs {
namespace {

std::string Vector(const Vector3& v) {
  std::ostringstream out;
  out.precision(10);
  // + 0.0 turns -0 into 0 in the echo.
  out << "[" << v.x() + 0.0 << ", " << v.y() + 0.0 << ", " << v.z() + 0.0 << "]";
  return out.str();
}

SceneAppearance LoadAppearance(const YamlReader& reader) {
  SceneAppearance look;
  reader.RejectUnknownKeys({"table_gray", "table_texture_contrast", "table_texture_period",
                            "post_gray", "plate_gray", "dot_gray", "tag_black_gray",
                            "tag_white_gray", "plate_scale", "tag_plate_margin",
                            "plate_thickness", "post_scale", "min_clearance", "ambient",
                            "diffuse", "light_direction_B", "disc_segments"});
  look.table_gray = reader.GetDouble("table_gray", look.table_gray);
  look.table_texture_contrast =
      reader.GetDouble("table_texture_contrast", look.table_texture_contrast);
  look.table_texture_period = reader.GetDouble("table_texture_period", look.table_texture_period);
  look.post_gray = reader.GetDouble("post_gray", look.post_gray);
  look.plate_gray = reader.GetDouble("plate_gray", look.plate_gray);
  look.dot_gray = reader.GetDouble("dot_gray", look.dot_gray);
  look.tag_black_gray = reader.GetDouble("tag_black_gray", look.tag_black_gray);
  look.tag_white_gray = reader.GetDouble("tag_white_gray", look.tag_white_gray);
  look.plate_scale = reader.GetDouble("plate_scale", look.plate_scale);
  look.tag_plate_margin = reader.GetDouble("tag_plate_margin", look.tag_plate_margin);
  look.plate_thickness = reader.GetDouble("plate_thickness", look.plate_thickness);
  look.post_scale = reader.GetDouble("post_scale", look.post_scale);
  look.min_clearance = reader.GetDouble("min_clearance", look.min_clearance);
  look.ambient = reader.GetDouble("ambient", look.ambient);
  look.diffuse = reader.GetDouble("diffuse", look.diffuse);
  if (reader.Has("light_direction_B")) {
    look.light_direction_B = reader.GetVector("light_direction_B", 3);
  }
  look.disc_segments = reader.GetInt("disc_segments", look.disc_segments);
  try {
    look.Validate();
  } catch (const std::invalid_argument& e) {
    reader.Fail("", "valid appearance values", e.what());
  }
  return look;
}

}  // namespace

void ValidateCameraSimTiming(const CameraSimConfig& config) {
  const auto fail = [&](const std::string& key, const std::string& expected, double received) {
    std::ostringstream message;
    message << (config.file.empty() ? "camera sim config" : config.file) << ": key '" << key
            << "': expected " << expected << ", received " << received;
    throw ConfigError(message.str());
  };
  if (!(config.frame_rate > 0.0 && config.frame_rate <= 1000.0)) {
    fail("frame_rate", "a rate in (0, 1000] Hz", config.frame_rate);
  }
  if (!(config.exposure_delay >= 0.0 && config.exposure_delay <= 1.0)) {
    fail("exposure_delay", "a delay in [0, 1] s", config.exposure_delay);
  }
  if (!(config.truth_timeout >= 0.0 && config.truth_timeout < 1.0 / config.frame_rate)) {
    fail("truth_timeout", "a wait in [0, 1/frame_rate) s so frames keep their schedule",
         config.truth_timeout);
  }
  if (!(config.max_truth_gap > 0.0 && config.max_truth_gap <= 1.0)) {
    fail("max_truth_gap", "a gap in (0, 1] s", config.max_truth_gap);
  }
}

CameraSimConfig LoadCameraSimConfig(const std::string& path) {
  return LoadCameraSimConfig(YamlReader::FromFile(path));
}

CameraSimConfig LoadCameraSimConfig(const YamlReader& reader) {
  reader.RejectUnknownKeys({"bus", "camera", "robot", "target", "X_BO", "table_height", "mode",
                            "tag_size", "board_inner_corners", "board_square", "frame_rate",
                            "supersampling", "noise_std",
                            "blur_sigma", "seed", "exposure_delay", "truth_timeout",
                            "max_truth_gap", "appearance"});
  CameraSimConfig config;
  config.file = reader.file();
  config.bus = BusConfigOf(reader);
  config.camera_file = reader.GetPath("camera");
  config.robot_file = reader.GetPath("robot");
  config.target_file = reader.GetPath("target");
  config.camera = LoadCameraConfig(config.camera_file);
  config.robot = LoadRobotConfig(config.robot_file);

  TargetSceneOptions& scene = config.scene;
  scene.target = LoadTargetConfig(config.target_file);
  scene.X_BO = reader.GetPose("X_BO");
  scene.table_height = reader.GetDouble("table_height", 0.0);
  const std::string mode = reader.GetString("mode", "dots");
  try {
    scene.mode = ParseMarkerMode(mode);
  } catch (const std::invalid_argument&) {
    reader.Fail("mode", "'dots', 'apriltag' or 'chessboard'", "'" + mode + "'");
  }
  scene.tag_size = reader.GetDouble("tag_size", scene.tag_size);
  if (!(scene.tag_size > 0.0)) {
    reader.Fail("tag_size", "a size > 0 m", std::to_string(scene.tag_size));
  }
  if (reader.Has("board_inner_corners")) {
    const std::vector<int> corners = reader.GetIntList("board_inner_corners");
    if (corners.size() != 2 || corners[0] < 2 || corners[1] < 2) {
      reader.Fail("board_inner_corners", "[cols, rows], each >= 2",
                  std::to_string(corners.size()) + " values");
    }
    scene.board_cols = corners[0];
    scene.board_rows = corners[1];
  }
  scene.board_square = reader.GetDouble("board_square", scene.board_square);
  if (!(scene.board_square > 0.0)) {
    reader.Fail("board_square", "a size > 0 m", std::to_string(scene.board_square));
  }
  if (reader.Has("appearance")) scene.appearance = LoadAppearance(reader.Child("appearance"));

  config.renderer.supersampling = reader.GetInt("supersampling", config.renderer.supersampling);
  try {
    config.renderer.Validate();
  } catch (const std::invalid_argument&) {
    reader.Fail("supersampling", "an integer in [1, 8]",
                std::to_string(config.renderer.supersampling));
  }
  config.sensor.noise_std = reader.GetDouble("noise_std", config.sensor.noise_std);
  config.sensor.blur_sigma = reader.GetDouble("blur_sigma", config.sensor.blur_sigma);
  const int seed = reader.GetInt("seed", 1);
  if (seed < 0) reader.Fail("seed", "an integer >= 0", std::to_string(seed));
  config.sensor.seed = static_cast<uint64_t>(seed);
  try {
    config.sensor.Validate();
  } catch (const std::invalid_argument& e) {
    reader.Fail("", "valid noise_std and blur_sigma", e.what());
  }

  config.frame_rate = reader.GetDouble("frame_rate", config.frame_rate);
  config.exposure_delay = reader.GetDouble("exposure_delay", config.exposure_delay);
  config.truth_timeout = reader.GetDouble("truth_timeout", config.truth_timeout);
  config.max_truth_gap = reader.GetDouble("max_truth_gap", config.max_truth_gap);
  ValidateCameraSimTiming(config);

  // The scene's own checks (overlapping plates, plates in the table, tag IDs), now, so a bad
  // target fails at load with the file named rather than at the first frame.
  try {
    BuildTargetScene(scene);
  } catch (const std::invalid_argument& e) {
    reader.Fail("target", "a target the camera sim can render from " + config.target_file,
                e.what());
  }
  return config;
}

std::string CameraSimConfigToYaml(const CameraSimConfig& config) {
  const SceneAppearance& look = config.scene.appearance;
  const CameraIntrinsics& k = config.camera.intrinsics;
  std::ostringstream out;
  out.precision(10);
  out << "camera: " << config.camera_file << "  # " << k.width << "x" << k.height
      << ", px " << k.px << ", py " << k.py << ", u0 " << k.u0 << ", v0 " << k.v0 << "\n"
      << "robot: " << config.robot_file << "  # " << config.robot.arm.joints.size()
      << " joints\n"
      << "target: " << config.target_file << "  # " << config.scene.target.labels.size()
      << " features\n"
      << "X_BO: {translation: " << Vector(config.scene.X_BO.translation())
      << ", rpy: " << Vector(RpyFromRotation(config.scene.X_BO.linear())) << "}  # m, rad\n"
      << "table_height: " << config.scene.table_height << "  # m\n"
      << "mode: " << MarkerModeName(config.scene.mode) << "\n"
      << "tag_size: " << config.scene.tag_size << "  # m\n"
      << "board_inner_corners: [" << config.scene.board_cols << ", " << config.scene.board_rows
      << "]\n"
      << "board_square: " << config.scene.board_square << "  # m\n"
      << "frame_rate: " << config.frame_rate << "  # Hz\n"
      << "supersampling: " << config.renderer.supersampling << "\n"
      << "noise_std: " << config.sensor.noise_std << "  # grey levels\n"
      << "blur_sigma: " << config.sensor.blur_sigma << "  # px\n"
      << "seed: " << config.sensor.seed << "\n"
      << "exposure_delay: " << config.exposure_delay << "  # s\n"
      << "truth_timeout: " << config.truth_timeout << "  # s\n"
      << "max_truth_gap: " << config.max_truth_gap << "  # s\n"
      << "appearance:\n"
      << "  table_gray: " << look.table_gray << "\n"
      << "  table_texture_contrast: " << look.table_texture_contrast << "\n"
      << "  table_texture_period: " << look.table_texture_period << "\n"
      << "  post_gray: " << look.post_gray << "\n"
      << "  plate_gray: " << look.plate_gray << "\n"
      << "  dot_gray: " << look.dot_gray << "\n"
      << "  tag_black_gray: " << look.tag_black_gray << "\n"
      << "  tag_white_gray: " << look.tag_white_gray << "\n"
      << "  plate_scale: " << look.plate_scale << "\n"
      << "  tag_plate_margin: " << look.tag_plate_margin << "\n"
      << "  plate_thickness: " << look.plate_thickness << "\n"
      << "  post_scale: " << look.post_scale << "\n"
      << "  min_clearance: " << look.min_clearance << "\n"
      << "  ambient: " << look.ambient << "\n"
      << "  diffuse: " << look.diffuse << "\n"
      << "  light_direction_B: " << Vector(look.light_direction_B) << "\n"
      << "  disc_segments: " << look.disc_segments << "\n";
  return out.str();
}

}  // namespace pbvs
