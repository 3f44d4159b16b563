#include "estimator_node/estimator_node_config.h"

#include "config/estimator_config.h"
#include "config/yaml_fields.h"

namespace pbvs {
namespace {

std::string PathOr(const YamlReader& reader, const std::string& key,
                   const std::string& default_file) {
  if (reader.Has(key)) return reader.GetPath(key);
  return reader.directory() + "/" + default_file;
}

}  // namespace

// Each options struct's keys, once (config/yaml_fields.h).
template <typename Archive>
void Serialize(Archive* a, FeaturePredictionOptions* o) {
  a->Visit("sigma_multiplier", &o->sigma_multiplier);
  a->Visit("margin_px", &o->margin_px);
  a->Visit("min_half_size_px", &o->min_half_size_px);
  a->Visit("max_half_size_px", &o->max_half_size_px);
  a->Visit("include_model_covariance", &o->include_model_covariance);
}

template <typename Archive>
void Serialize(Archive* a, HandEyeRefinerOptions* o) {
  a->Visit("enabled", &o->enabled);
  a->Visit("view_interval_s", &o->view_interval_s);
  a->Visit("min_view_translation", &o->min_view_translation);
  a->Visit("min_view_rotation", &o->min_view_rotation);
  a->Visit("max_views", &o->max_views);
  a->Visit("min_views", &o->min_views);
  a->Visit("refine_interval_s", &o->refine_interval_s);
  a->Visit("max_iterations", &o->max_iterations);
  a->Visit("prior_translation_std", &o->prior_translation_std);
  a->Visit("prior_rotation_std", &o->prior_rotation_std);
  a->Visit("trusted_translation_std", &o->trusted_translation_std);
  a->Visit("trusted_rotation_std", &o->trusted_rotation_std);
  a->Visit("max_rms_ratio", &o->max_rms_ratio);
}

template <typename Archive>
void Serialize(Archive* a, EstimatorNodeOptions* o) {
  a->Visit("joint_history_s", &o->joint_history.span_s);
  a->Visit("max_wait_s", &o->max_wait_s);
  a->Visit("max_extrapolation_s", &o->max_extrapolation_s);
  a->Visit("max_buffered_frames", &o->max_buffered_frames);
  a->Visit("reinit_after_lost_s", &o->reinit_after_lost_s);
  a->Visit("nominal_frame_rate_hz", &o->nominal_frame_rate_hz);
  a->Visit("model_republish_interval_s", &o->model_republish_interval_s);
  a->Visit("publish_predictions", &o->publish_predictions);
  a->Visit("joint_velocity_window_s", &o->joint_velocity_window_s);
  a->VisitChild("prediction", &o->prediction, "valid feature prediction options");
  a->VisitChild("hand_eye", &o->hand_eye, "valid hand-eye refinement options");
}

EstimatorNodeConfig LoadEstimatorNodeConfig(const std::string& path) {
  return LoadEstimatorNodeConfig(YamlReader::FromFile(path));
}

EstimatorNodeConfig LoadEstimatorNodeConfig(const YamlReader& reader) {
  EstimatorNodeConfig config;
  // The node's own keys, and the files of the configs it reads.
  ReadYamlFields(reader, &config.node, {"bus", "camera", "robot", "target", "estimator"});
  config.bus = BusConfigOf(reader);
  config.camera_file = PathOr(reader, "camera", "camera.yaml");
  config.robot_file = PathOr(reader, "robot", "robot.yaml");
  config.target_file = PathOr(reader, "target", "target.yaml");
  config.estimator_file = PathOr(reader, "estimator", "estimator.yaml");
  config.camera = LoadCameraConfig(config.camera_file);
  config.robot = LoadRobotConfig(config.robot_file);
  config.target = LoadTargetConfig(config.target_file);
  config.estimator = LoadEstimatorOptions(config.estimator_file);
  reader.Check("", "valid estimator node options", [&] { config.node.Validate(); });
  // A target the camera or the arm cannot serve is a config error too.
  reader.Check("", "camera, robot, target and estimator configs that fit together",
               [&] { MakeEstimatorNode(config); });
  return config;
}

std::string EstimatorNodeOptionsToYaml(const EstimatorNodeOptions& o) { return WriteYamlFields(o); }

EstimatorNode MakeEstimatorNode(const EstimatorNodeConfig& config) {
  return EstimatorNode(config.camera, config.robot, config.target, config.estimator, config.node);
}

}  // namespace pbvs
