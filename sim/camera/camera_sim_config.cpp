#include "sim/camera/camera_sim_config.h"

#include <sstream>
#include <stdexcept>

#include "config/target_config.h"
#include "config/yaml_fields.h"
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

}  // namespace

// The appearance's keys, once (config/yaml_fields.h).
template <typename Archive>
void Serialize(Archive* a, SceneAppearance* o) {
  a->Visit("table_gray", &o->table_gray);
  a->Visit("table_texture_contrast", &o->table_texture_contrast);
  a->Visit("table_texture_period", &o->table_texture_period);
  a->Visit("post_gray", &o->post_gray);
  a->Visit("plate_gray", &o->plate_gray);
  a->Visit("dot_gray", &o->dot_gray);
  a->Visit("tag_black_gray", &o->tag_black_gray);
  a->Visit("tag_white_gray", &o->tag_white_gray);
  a->Visit("plate_scale", &o->plate_scale);
  a->Visit("tag_plate_margin", &o->tag_plate_margin);
  a->Visit("plate_thickness", &o->plate_thickness);
  a->Visit("post_scale", &o->post_scale);
  a->Visit("min_clearance", &o->min_clearance);
  a->Visit("ambient", &o->ambient);
  a->Visit("diffuse", &o->diffuse);
  a->Visit("light_direction_B", &o->light_direction_B);
  a->Visit("disc_segments", &o->disc_segments);
}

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
  if (reader.Has("appearance")) {
    const YamlReader appearance = reader.Child("appearance");
    ReadYamlFields(appearance, &scene.appearance);
    appearance.Check("", "valid appearance values", [&] { scene.appearance.Validate(); });
  }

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
      << "appearance:\n";
  // The appearance's echo, indented under its key.
  std::istringstream lines(WriteYamlFields(look));
  for (std::string line; std::getline(lines, line);) out << "  " << line << "\n";
  return out.str();
}

}  // namespace pbvs
