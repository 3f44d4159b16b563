#include "config/estimator_config.h"

#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "config/yaml_format.h"

namespace pbvs {
namespace {}  // namespace

EstimatorOptions LoadEstimatorOptions(const std::string& path) {
  return LoadEstimatorOptions(YamlReader::FromFile(path));
}

EstimatorOptions LoadEstimatorOptions(const YamlReader& reader) {
  reader.RejectUnknownKeys({"initialization", "target_plane_height", "rough", "pose_ekf",
                            "model_ekf", "model_update_interval", "min_parallax_deg",
                            "init_min_parallax_deg", "rough_initial_model_std",
                            "midpoint_initial_model_std", "model_converged_std", "lost_timeout",
                            "midpoint_after_rough", "model_update_pairs",
                            "overlapping_pairs_noise_scale", "retry_skipped_updates",
                            "nis_monitor"});
  EstimatorOptions o;
  const std::string init = reader.GetString("initialization", "rough");
  if (init == "rough") {
    o.initialization = InitializationMethod::kRough;
  } else if (init == "midpoint") {
    o.initialization = InitializationMethod::kMidpoint;
  } else {
    reader.Fail("initialization", "'rough' or 'midpoint'", "'" + init + "'");
  }
  o.target_plane_height = reader.GetDouble("target_plane_height", o.target_plane_height);
  o.model_update_interval = reader.GetInt("model_update_interval", o.model_update_interval);
  const std::string pairs =
      reader.GetString("model_update_pairs", ModelUpdatePairsName(o.model_update_pairs));
  if (pairs == "paper") {
    o.model_update_pairs = ModelUpdatePairs::kPaper;
  } else if (pairs == "every_frame") {
    o.model_update_pairs = ModelUpdatePairs::kEveryFrame;
  } else if (pairs == "disjoint") {
    o.model_update_pairs = ModelUpdatePairs::kDisjoint;
  } else {
    reader.Fail("model_update_pairs", "'paper', 'every_frame' or 'disjoint'", "'" + pairs + "'");
  }
  o.overlapping_pairs_noise_scale =
      reader.GetDouble("overlapping_pairs_noise_scale", o.overlapping_pairs_noise_scale);
  o.retry_skipped_updates = reader.GetBool("retry_skipped_updates", o.retry_skipped_updates);
  o.min_parallax_deg = reader.GetDouble("min_parallax_deg", o.min_parallax_deg);
  o.init_min_parallax_deg = reader.GetDouble("init_min_parallax_deg", o.init_min_parallax_deg);
  o.rough_initial_model_std =
      reader.GetDouble("rough_initial_model_std", o.rough_initial_model_std);
  o.midpoint_initial_model_std =
      reader.GetDouble("midpoint_initial_model_std", o.midpoint_initial_model_std);
  o.model_converged_std = reader.GetDouble("model_converged_std", o.model_converged_std);
  o.lost_timeout = reader.GetDouble("lost_timeout", o.lost_timeout);
  o.midpoint_after_rough = reader.GetBool("midpoint_after_rough", o.midpoint_after_rough);
  if (reader.Has("rough")) {
    const YamlReader rough = reader.Child("rough");
    rough.RejectUnknownKeys({"roll_step_deg", "refine_roll"});
    o.rough.roll_step_deg = rough.GetDouble("roll_step_deg", o.rough.roll_step_deg);
    o.rough.refine_roll = rough.GetBool("refine_roll", o.rough.refine_roll);
    rough.Check("", "valid rough estimator options", [&] { o.rough.Validate(); });
  }
  if (reader.Has("pose_ekf")) {
    const YamlReader pose = reader.Child("pose_ekf");
    pose.RejectUnknownKeys({"pixel_std", "linear_acceleration_psd", "angular_acceleration_psd",
                            "initial_position_std", "initial_angle_std", "initial_linear_rate_std",
                            "initial_angular_rate_std", "min_features", "gate_chi2", "ego_motion"});
    PoseEkfOptions& p = o.pose_ekf;
    p.pixel_std = pose.GetDouble("pixel_std", p.pixel_std);
    p.process_noise.linear_acceleration_psd =
        pose.GetDouble("linear_acceleration_psd", p.process_noise.linear_acceleration_psd);
    p.process_noise.angular_acceleration_psd =
        pose.GetDouble("angular_acceleration_psd", p.process_noise.angular_acceleration_psd);
    p.initial_position_std = pose.GetDouble("initial_position_std", p.initial_position_std);
    p.initial_angle_std = pose.GetDouble("initial_angle_std", p.initial_angle_std);
    p.initial_linear_rate_std =
        pose.GetDouble("initial_linear_rate_std", p.initial_linear_rate_std);
    p.initial_angular_rate_std =
        pose.GetDouble("initial_angular_rate_std", p.initial_angular_rate_std);
    p.min_features = pose.GetInt("min_features", p.min_features);
    p.gate_chi2 = pose.GetDouble("gate_chi2", p.gate_chi2);
    p.ego_motion = pose.GetBool("ego_motion", p.ego_motion);
    pose.Check("", "valid pose EKF options", [&] { p.Validate(); });
  }
  if (reader.Has("nis_monitor")) {
    const YamlReader nis = reader.Child("nis_monitor");
    nis.RejectUnknownKeys({"window", "false_alarm"});
    o.nis_monitor.window = nis.GetInt("window", o.nis_monitor.window);
    o.nis_monitor.false_alarm = nis.GetDouble("false_alarm", o.nis_monitor.false_alarm);
    nis.Check("", "valid NIS monitor options", [&] { o.nis_monitor.Validate(); });
  }
  if (reader.Has("model_ekf")) {
    const YamlReader model = reader.Child("model_ekf");
    model.RejectUnknownKeys({"measurement_noise_scale", "frame_noise", "estimate_target_pose",
                             "initial_target_position_std", "initial_target_angle_std",
                             "relinearisation_window", "noise_at_estimate"});
    ModelEkfOptions& m = o.model_ekf;
    m.frame_noise = model.GetBool("frame_noise", m.frame_noise);
    m.measurement_noise_scale =
        model.GetDouble("measurement_noise_scale", m.measurement_noise_scale);
    m.estimate_target_pose = model.GetBool("estimate_target_pose", m.estimate_target_pose);
    m.initial_target_position_std =
        model.GetDouble("initial_target_position_std", m.initial_target_position_std);
    m.initial_target_angle_std =
        model.GetDouble("initial_target_angle_std", m.initial_target_angle_std);
    m.relinearisation_window = model.GetInt("relinearisation_window", m.relinearisation_window);
    m.noise_at_estimate = model.GetBool("noise_at_estimate", m.noise_at_estimate);
    model.Check("", "valid model EKF options", [&] { o.model_ekf.Validate(); });
  }
  reader.Check("", "valid estimator options", [&] { o.Validate(); });
  return o;
}

std::string EstimatorOptionsToYaml(const EstimatorOptions& o) {
  std::ostringstream out;
  out << "initialization: "
      << (o.initialization == InitializationMethod::kRough ? "rough" : "midpoint") << "\n"
      << "target_plane_height: " << FormatYamlNumber(o.target_plane_height) << "\n"
      << "model_update_interval: " << o.model_update_interval << "\n"
      << "model_update_pairs: " << ModelUpdatePairsName(o.model_update_pairs) << "\n"
      << "overlapping_pairs_noise_scale: " << FormatYamlNumber(o.overlapping_pairs_noise_scale)
      << "\n"
      << "retry_skipped_updates: " << (o.retry_skipped_updates ? "true" : "false") << "\n"
      << "min_parallax_deg: " << FormatYamlNumber(o.min_parallax_deg) << "\n"
      << "init_min_parallax_deg: " << FormatYamlNumber(o.init_min_parallax_deg) << "\n"
      << "rough_initial_model_std: " << FormatYamlNumber(o.rough_initial_model_std) << "\n"
      << "midpoint_initial_model_std: " << FormatYamlNumber(o.midpoint_initial_model_std) << "\n"
      << "model_converged_std: " << FormatYamlNumber(o.model_converged_std) << "\n"
      << "lost_timeout: " << FormatYamlNumber(o.lost_timeout) << "\n"
      << "midpoint_after_rough: " << (o.midpoint_after_rough ? "true" : "false") << "\n"
      << "rough: {roll_step_deg: " << FormatYamlNumber(o.rough.roll_step_deg)
      << ", refine_roll: " << (o.rough.refine_roll ? "true" : "false") << "}\n"
      << "pose_ekf: {pixel_std: " << FormatYamlNumber(o.pose_ekf.pixel_std)
      << ", linear_acceleration_psd: "
      << FormatYamlNumber(o.pose_ekf.process_noise.linear_acceleration_psd)
      << ", angular_acceleration_psd: "
      << FormatYamlNumber(o.pose_ekf.process_noise.angular_acceleration_psd)
      << ", initial_position_std: " << FormatYamlNumber(o.pose_ekf.initial_position_std)
      << ", initial_angle_std: " << FormatYamlNumber(o.pose_ekf.initial_angle_std)
      << ", initial_linear_rate_std: " << FormatYamlNumber(o.pose_ekf.initial_linear_rate_std)
      << ", initial_angular_rate_std: " << FormatYamlNumber(o.pose_ekf.initial_angular_rate_std)
      << ", min_features: " << o.pose_ekf.min_features
      << ", gate_chi2: " << FormatYamlNumber(o.pose_ekf.gate_chi2)
      << ", ego_motion: " << (o.pose_ekf.ego_motion ? "true" : "false") << "}\n"
      << "model_ekf: {measurement_noise_scale: "
      << FormatYamlNumber(o.model_ekf.measurement_noise_scale)
      << ", frame_noise: " << (o.model_ekf.frame_noise ? "true" : "false")
      << ", estimate_target_pose: " << (o.model_ekf.estimate_target_pose ? "true" : "false")
      << ", initial_target_position_std: "
      << FormatYamlNumber(o.model_ekf.initial_target_position_std)
      << ", initial_target_angle_std: " << FormatYamlNumber(o.model_ekf.initial_target_angle_std)
      << ", relinearisation_window: " << o.model_ekf.relinearisation_window
      << ", noise_at_estimate: " << (o.model_ekf.noise_at_estimate ? "true" : "false") << "}\n"
      << "nis_monitor: {window: " << o.nis_monitor.window
      << ", false_alarm: " << FormatYamlNumber(o.nis_monitor.false_alarm) << "}\n";
  return out.str();
}

}  // namespace pbvs
