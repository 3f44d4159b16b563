#include "sim/camera/camera_sim_config.h"

#include <sstream>
#include <stdexcept>

#include "config/target_config.h"
#include "config/yaml_fields.h"

namespace pbvs {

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

// The sim's own keys, once (config/yaml_fields.h); bus, camera, robot and target are files
// the loader reads. Ranges that span keys (the sensor's, the renderer's, the timing) are
// the options' own checks, run by the loader.
template <typename Archive>
void Serialize(Archive* a, CameraSimConfig* c) {
  TargetSceneOptions* scene = &c->scene;
  const auto positive = [](double value) { return value > 0.0; };
  a->VisitPose("X_BO", &scene->X_BO);
  a->Visit("table_height", &scene->table_height);
  a->VisitEnum("mode", &scene->mode,
               EnumNames<MarkerMode>{{MarkerMode::kDots, "dots"},
                                     {MarkerMode::kAprilTag, "apriltag"},
                                     {MarkerMode::kChessboard, "chessboard"}});
  a->VisitChecked("tag_size", &scene->tag_size, "a size > 0 m", positive);
  a->VisitRange("board_inner_corners", &scene->board_cols, &scene->board_rows,
                "[cols, rows], each >= 2");
  a->VisitChecked("board_square", &scene->board_square, "a size > 0 m", positive);
  a->Visit("frame_rate", &c->frame_rate);
  a->Visit("supersampling", &c->renderer.supersampling);
  a->Visit("noise_std", &c->sensor.noise_std);
  a->Visit("blur_sigma", &c->sensor.blur_sigma);
  a->Visit("seed", &c->sensor.seed);
  a->Visit("exposure_delay", &c->exposure_delay);
  a->Visit("truth_timeout", &c->truth_timeout);
  a->Visit("max_truth_gap", &c->max_truth_gap);
  a->VisitChild("appearance", &scene->appearance, "valid appearance values");
}

CameraSimConfig LoadCameraSimConfig(const YamlReader& reader) {
  CameraSimConfig config;
  config.file = reader.file();
  ReadYamlFields(reader, &config, {"bus", "camera", "robot", "target"});
  TargetSceneOptions& scene = config.scene;
  if (scene.board_cols < 2 || scene.board_rows < 2) {
    reader.Fail("board_inner_corners", "[cols, rows], each >= 2",
                "[" + std::to_string(scene.board_cols) + ", " +
                    std::to_string(scene.board_rows) + "]");
  }
  try {
    config.renderer.Validate();
  } catch (const std::invalid_argument&) {
    reader.Fail("supersampling", "an integer in [1, 8]",
                std::to_string(config.renderer.supersampling));
  }
  try {
    config.sensor.Validate();
  } catch (const std::invalid_argument& e) {
    reader.Fail("", "valid noise_std and blur_sigma", e.what());
  }
  ValidateCameraSimTiming(config);
  config.bus = BusConfigOf(reader);
  config.camera_file = reader.GetPath("camera");
  config.robot_file = reader.GetPath("robot");
  config.target_file = reader.GetPath("target");
  config.camera = LoadCameraConfig(config.camera_file);
  config.robot = LoadRobotConfig(config.robot_file);
  scene.target = LoadTargetConfig(config.target_file);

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
  const CameraIntrinsics& k = config.camera.intrinsics;
  std::ostringstream out;
  out.precision(10);
  out << "camera: " << config.camera_file << "  # " << k.width << "x" << k.height
      << ", px " << k.px << ", py " << k.py << ", u0 " << k.u0 << ", v0 " << k.v0 << "\n"
      << "robot: " << config.robot_file << "  # " << config.robot.arm.joints.size()
      << " joints\n"
      << "target: " << config.target_file << "  # " << config.scene.target.labels.size()
      << " features\n"
      << WriteYamlFields(config);
  return out.str();
}

}  // namespace pbvs
