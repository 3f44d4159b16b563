#include "estimator_node/estimator_node_config.h"

#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "config/estimator_config.h"
#include "config/yaml_format.h"

namespace pbvs {
namespace {

const char* Bool(bool value) { return value ? "true" : "false"; }

std::string PathOr(const YamlReader& reader, const std::string& key,
                   const std::string& default_file) {
  if (reader.Has(key)) return reader.GetPath(key);
  return reader.directory() + "/" + default_file;
}

FeaturePredictionOptions LoadPredictionOptions(const YamlReader& section) {
  section.RejectUnknownKeys({"sigma_multiplier", "margin_px", "min_half_size_px",
                             "max_half_size_px", "include_model_covariance"});
  FeaturePredictionOptions o;
  o.sigma_multiplier = section.GetDouble("sigma_multiplier", o.sigma_multiplier);
  o.margin_px = section.GetDouble("margin_px", o.margin_px);
  o.min_half_size_px = section.GetDouble("min_half_size_px", o.min_half_size_px);
  o.max_half_size_px = section.GetDouble("max_half_size_px", o.max_half_size_px);
  o.include_model_covariance =
      section.GetBool("include_model_covariance", o.include_model_covariance);
  section.Check("", "valid feature prediction options", [&] { o.Validate(); });
  return o;
}

}  // namespace

EstimatorNodeConfig LoadEstimatorNodeConfig(const std::string& path) {
  return LoadEstimatorNodeConfig(YamlReader::FromFile(path));
}

EstimatorNodeConfig LoadEstimatorNodeConfig(const YamlReader& reader) {
  reader.RejectUnknownKeys({"bus", "camera", "robot", "target", "estimator", "joint_history_s",
                            "max_wait_s", "max_extrapolation_s", "max_buffered_frames",
                            "reinit_after_lost_s", "nominal_frame_rate_hz",
                            "model_republish_interval_s", "publish_predictions",
                            "joint_velocity_window_s", "prediction"});
  EstimatorNodeConfig config;
  config.bus = BusConfigOf(reader);
  config.camera_file = PathOr(reader, "camera", "camera.yaml");
  config.robot_file = PathOr(reader, "robot", "robot.yaml");
  config.target_file = PathOr(reader, "target", "target.yaml");
  config.estimator_file = PathOr(reader, "estimator", "estimator.yaml");
  config.camera = LoadCameraConfig(config.camera_file);
  config.robot = LoadRobotConfig(config.robot_file);
  config.target = LoadTargetConfig(config.target_file);
  config.estimator = LoadEstimatorOptions(config.estimator_file);

  EstimatorNodeOptions& o = config.node;
  o.joint_history.span_s = reader.GetDouble("joint_history_s", o.joint_history.span_s);
  o.max_wait_s = reader.GetDouble("max_wait_s", o.max_wait_s);
  o.max_extrapolation_s = reader.GetDouble("max_extrapolation_s", o.max_extrapolation_s);
  o.max_buffered_frames = reader.GetInt("max_buffered_frames", o.max_buffered_frames);
  o.reinit_after_lost_s = reader.GetDouble("reinit_after_lost_s", o.reinit_after_lost_s);
  o.nominal_frame_rate_hz = reader.GetDouble("nominal_frame_rate_hz", o.nominal_frame_rate_hz);
  o.model_republish_interval_s =
      reader.GetDouble("model_republish_interval_s", o.model_republish_interval_s);
  o.publish_predictions = reader.GetBool("publish_predictions", o.publish_predictions);
  o.joint_velocity_window_s =
      reader.GetDouble("joint_velocity_window_s", o.joint_velocity_window_s);
  if (reader.Has("prediction")) o.prediction = LoadPredictionOptions(reader.Child("prediction"));
  reader.Check("", "valid estimator node options", [&] { o.Validate(); });
  // A target the camera or the arm cannot serve is a config error too.
  reader.Check("", "camera, robot, target and estimator configs that fit together",
               [&] { MakeEstimatorNode(config); });
  return config;
}

std::string EstimatorNodeOptionsToYaml(const EstimatorNodeOptions& o) {
  std::ostringstream out;
  out << "joint_history_s: " << FormatYamlNumber(o.joint_history.span_s) << "\n"
      << "max_wait_s: " << FormatYamlNumber(o.max_wait_s) << "\n"
      << "max_extrapolation_s: " << FormatYamlNumber(o.max_extrapolation_s) << "\n"
      << "max_buffered_frames: " << o.max_buffered_frames << "\n"
      << "reinit_after_lost_s: " << FormatYamlNumber(o.reinit_after_lost_s) << "\n"
      << "nominal_frame_rate_hz: " << FormatYamlNumber(o.nominal_frame_rate_hz) << "\n"
      << "model_republish_interval_s: " << FormatYamlNumber(o.model_republish_interval_s) << "\n"
      << "publish_predictions: " << Bool(o.publish_predictions) << "\n"
      << "joint_velocity_window_s: " << FormatYamlNumber(o.joint_velocity_window_s) << "\n"
      << "prediction: {sigma_multiplier: " << FormatYamlNumber(o.prediction.sigma_multiplier)
      << ", margin_px: " << FormatYamlNumber(o.prediction.margin_px)
      << ", min_half_size_px: " << FormatYamlNumber(o.prediction.min_half_size_px)
      << ", max_half_size_px: " << FormatYamlNumber(o.prediction.max_half_size_px)
      << ", include_model_covariance: " << Bool(o.prediction.include_model_covariance) << "}\n";
  return out.str();
}

EstimatorNode MakeEstimatorNode(const EstimatorNodeConfig& config) {
  return EstimatorNode(config.camera, config.robot, config.target, config.estimator, config.node);
}

}  // namespace pbvs
