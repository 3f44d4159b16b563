#pragma once
// Loads config/estimator.yaml into EstimatorOptions (every key optional; the defaults are
// those of the option structs). Each struct's keys are declared once, below (yaml_fields.h).

#include <string>

#include "config/yaml_fields.h"
#include "config/yaml_reader.h"
#include "estimation/estimator_options.h"

namespace pbvs {

EstimatorOptions LoadEstimatorOptions(const std::string& path);
EstimatorOptions LoadEstimatorOptions(const YamlReader& reader);

// The options as YAML, for the start-up echo of every process; it reloads to the same options.
std::string EstimatorOptionsToYaml(const EstimatorOptions& options);

template <typename Archive>
void Serialize(Archive* a, RoughEstimatorOptions* o) {
  a->Visit("roll_step_deg", &o->roll_step_deg);
  a->Visit("refine_roll", &o->refine_roll);
}

template <typename Archive>
void Serialize(Archive* a, PoseEkfOptions* o) {
  a->Visit("pixel_std", &o->pixel_std);
  a->Visit("linear_acceleration_psd", &o->process_noise.linear_acceleration_psd);
  a->Visit("angular_acceleration_psd", &o->process_noise.angular_acceleration_psd);
  a->Visit("initial_position_std", &o->initial_position_std);
  a->Visit("initial_angle_std", &o->initial_angle_std);
  a->Visit("initial_linear_rate_std", &o->initial_linear_rate_std);
  a->Visit("initial_angular_rate_std", &o->initial_angular_rate_std);
  a->Visit("min_features", &o->min_features);
  a->Visit("gate_chi2", &o->gate_chi2);
  a->Visit("ego_motion", &o->ego_motion);
  a->Visit("still_translation", &o->still_translation);
  a->Visit("still_rotation", &o->still_rotation);
}

template <typename Archive>
void Serialize(Archive* a, ModelEkfOptions* o) {
  a->Visit("measurement_noise_scale", &o->measurement_noise_scale);
  a->Visit("frame_noise", &o->frame_noise);
  a->Visit("estimate_target_pose", &o->estimate_target_pose);
  a->Visit("initial_target_position_std", &o->initial_target_position_std);
  a->Visit("initial_target_angle_std", &o->initial_target_angle_std);
  a->Visit("relinearisation_window", &o->relinearisation_window);
  a->Visit("noise_at_estimate", &o->noise_at_estimate);
}

template <typename Archive>
void Serialize(Archive* a, NisMonitorOptions* o) {
  a->Visit("window", &o->window);
  a->Visit("false_alarm", &o->false_alarm);
}

template <typename Archive>
void Serialize(Archive* a, EstimatorOptions* o) {
  a->VisitEnum("initialization", &o->initialization,
               EnumNames<InitializationMethod>{{InitializationMethod::kRough, "rough"},
                                               {InitializationMethod::kMidpoint, "midpoint"}});
  a->Visit("target_plane_height", &o->target_plane_height);
  a->Visit("model_update_interval", &o->model_update_interval);
  a->VisitEnum("model_update_pairs", &o->model_update_pairs,
               EnumNames<ModelUpdatePairs>{{ModelUpdatePairs::kPaper, "paper"},
                                           {ModelUpdatePairs::kEveryFrame, "every_frame"},
                                           {ModelUpdatePairs::kDisjoint, "disjoint"}});
  a->Visit("overlapping_pairs_noise_scale", &o->overlapping_pairs_noise_scale);
  a->Visit("retry_skipped_updates", &o->retry_skipped_updates);
  a->Visit("min_parallax_deg", &o->min_parallax_deg);
  a->Visit("init_min_parallax_deg", &o->init_min_parallax_deg);
  a->Visit("rough_initial_model_std", &o->rough_initial_model_std);
  a->Visit("midpoint_initial_model_std", &o->midpoint_initial_model_std);
  a->Visit("model_converged_std", &o->model_converged_std);
  a->Visit("lost_timeout", &o->lost_timeout);
  a->Visit("midpoint_after_rough", &o->midpoint_after_rough);
  a->VisitChild("rough", &o->rough, "valid rough estimator options");
  a->VisitChild("pose_ekf", &o->pose_ekf, "valid pose EKF options");
  a->VisitChild("model_ekf", &o->model_ekf, "valid model EKF options");
  a->VisitChild("nis_monitor", &o->nis_monitor, "valid NIS monitor options");
}

}  // namespace pbvs
