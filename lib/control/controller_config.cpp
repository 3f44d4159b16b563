#include "control/controller_config.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "config/motion_config.h"
#include "config/yaml_format.h"
#include "geometry/roll_pitch_yaw.h"

namespace pbvs {
namespace {

constexpr double kRadiansPerDegree = M_PI / 180.0;

std::string List(const Eigen::VectorXd& values) {
  std::string text = "[";
  for (int i = 0; i < values.size(); ++i) text += (i ? ", " : "") + FormatYamlNumber(values[i]);
  return text + "]";
}

void CheckRate(const YamlReader& reader, const char* key, double rate) {
  if (!(rate >= 10.0 && rate <= 1000.0)) {
    reader.Fail(key, "a rate in [10, 1000] Hz (the robot holds after 0.1 s without commands)",
                FormatYamlNumber(rate));
  }
}

}  // namespace

ControllerConfig LoadControllerConfig(const std::string& path) {
  return LoadControllerConfig(YamlReader::FromFile(path));
}

ControllerConfig LoadControllerConfig(const YamlReader& reader) {
  reader.RejectUnknownKeys({"bus", "robot", "camera", "target", "command_rate_hz", "status_rate_hz",
                            "desired", "gain", "task_priority", "align_before_approach_deg",
                            "convergence", "min_pose_features", "timeouts",
                            "pose_period", "limits", "excite", "reachability"});
  ControllerConfig config;
  config.bus = BusConfigOf(reader);
  config.robot_path = reader.GetPath("robot");
  config.camera_path = reader.GetPath("camera");
  config.robot = LoadRobotConfig(config.robot_path);
  config.camera = LoadCameraConfig(config.camera_path);
  PbvsControllerOptions& o = config.controller;
  o.camera = config.camera.intrinsics;
  if (reader.Has("target")) {
    config.target_path = reader.GetPath("target");
    const TargetConfig target = LoadTargetConfig(config.target_path);
    for (size_t j = 0; j < target.labels.size(); ++j) {
      o.dot_diameters[target.labels[j]] = target.dot_diameters[j];
    }
  }
  config.command_rate_hz = reader.GetDouble("command_rate_hz", config.command_rate_hz);
  CheckRate(reader, "command_rate_hz", config.command_rate_hz);
  config.status_rate_hz = reader.GetDouble("status_rate_hz", config.status_rate_hz);
  CheckRate(reader, "status_rate_hz", config.status_rate_hz);

  const YamlReader desired = reader.Child("desired");
  desired.RejectUnknownKeys({"X_EO"});
  o.X_EO_desired = desired.GetPose("X_EO");

  if (reader.Has("gain")) {
    const YamlReader gain = reader.Child("gain");
    gain.RejectUnknownKeys({"constant", "at_zero", "at_infinity", "slope_at_zero"});
    if (gain.Has("constant")) {
      if (gain.Has("at_zero") || gain.Has("at_infinity") || gain.Has("slope_at_zero")) {
        gain.Fail("constant",
                  "either 'constant' or the adaptive at_zero, at_infinity, "
                  "slope_at_zero",
                  "both");
      }
      o.gain = PbvsGain::Constant(gain.GetDouble("constant"));
    } else {
      o.gain.at_zero = gain.GetDouble("at_zero", o.gain.at_zero);
      o.gain.at_infinity = gain.GetDouble("at_infinity", o.gain.at_infinity);
      o.gain.slope_at_zero = gain.GetDouble("slope_at_zero", o.gain.slope_at_zero);
    }
    gain.Check("", "a valid gain", [&] { o.gain.Validate(); });
  }
  const std::string priority = reader.GetString("task_priority", "translation_first");
  if (priority == "translation_first") {
    o.priority = PbvsPriority::kTranslationFirst;
  } else if (priority == "none") {
    o.priority = PbvsPriority::kNone;
  } else {
    reader.Fail("task_priority", "'translation_first' or 'none'", "'" + priority + "'");
  }
  o.align_before_approach =
      kRadiansPerDegree * reader.GetDouble("align_before_approach_deg",
                                           o.align_before_approach / kRadiansPerDegree);
  if (reader.Has("convergence")) {
    const YamlReader c = reader.Child("convergence");
    c.RejectUnknownKeys({"translation", "rotation_deg", "samples"});
    o.converged_translation = c.GetDouble("translation", o.converged_translation);
    o.converged_rotation =
        kRadiansPerDegree * c.GetDouble("rotation_deg", o.converged_rotation / kRadiansPerDegree);
    o.converged_samples = c.GetInt("samples", o.converged_samples);
  }
  o.min_pose_features = reader.GetInt("min_pose_features", o.min_pose_features);
  if (reader.Has("timeouts")) {
    const YamlReader t = reader.Child("timeouts");
    t.RejectUnknownKeys({"pose", "robot_status", "command_keepalive"});
    o.pose_timeout = t.GetDouble("pose", o.pose_timeout);
    o.robot_status_timeout = t.GetDouble("robot_status", o.robot_status_timeout);
    o.command_keepalive = t.GetDouble("command_keepalive", o.command_keepalive);
  }
  if (reader.Has("pose_period")) {
    const YamlReader p = reader.Child("pose_period");
    p.RejectUnknownKeys({"nominal", "max"});
    o.nominal_pose_period = p.GetDouble("nominal", o.nominal_pose_period);
    o.max_pose_period = p.GetDouble("max", o.max_pose_period);
  }
  if (reader.Has("limits")) {
    const YamlReader l = reader.Child("limits");
    l.RejectUnknownKeys({"velocity_factor", "position_margin", "command_base_tolerance"});
    o.velocity_limit_factor = l.GetDouble("velocity_factor", o.velocity_limit_factor);
    o.position_limit_margin = l.GetDouble("position_margin", o.position_limit_margin);
    o.command_base_tolerance = l.GetDouble("command_base_tolerance", o.command_base_tolerance);
  }
  const YamlReader excite = reader.Child("excite");
  excite.RejectUnknownKeys({"enabled", "plan", "target", "while_initialising", "approach_time",
                            "motion", "model_converged"});
  o.excite = excite.GetBool("enabled", o.excite);
  const std::string plan = excite.GetString("plan", ToString(o.excitation_plan));
  if (plan == "target") {
    o.excitation_plan = ExcitationPlanKind::kTarget;
  } else if (plan == "base_ellipse") {
    o.excitation_plan = ExcitationPlanKind::kBaseEllipse;
  } else {
    excite.Fail("plan", "'target' or 'base_ellipse'", "'" + plan + "'");
  }
  if (excite.Has("target")) {
    const YamlReader t = excite.Child("target");
    t.RejectUnknownKeys({"parallax_deg", "period", "ramp_time", "image_margin_px",
                         "min_separation_px", "min_scale", "shrink_factor", "centre_speed",
                         "replan_period", "samples"});
    TargetExcitationOptions& te = o.target_excitation;
    if (t.Has("parallax_deg")) te.parallax = kRadiansPerDegree * t.GetVector("parallax_deg", 2);
    te.period = t.GetDouble("period", te.period);
    te.ramp_time = t.GetDouble("ramp_time", te.ramp_time);
    te.image_margin_px = t.GetDouble("image_margin_px", te.image_margin_px);
    te.min_separation_px = t.GetDouble("min_separation_px", te.min_separation_px);
    te.min_scale = t.GetDouble("min_scale", te.min_scale);
    te.shrink_factor = t.GetDouble("shrink_factor", te.shrink_factor);
    te.centre_speed = t.GetDouble("centre_speed", te.centre_speed);
    te.replan_period = t.GetDouble("replan_period", te.replan_period);
    te.samples = t.GetInt("samples", te.samples);
    t.Check("", "valid target-excitation options", [&] { te.Validate(); });
  }
  o.excite_while_initialising = excite.GetBool("while_initialising", o.excite_while_initialising);
  o.excitation.approach_time = excite.GetDouble("approach_time", o.excitation.approach_time);
  if (o.excitation_plan == ExcitationPlanKind::kBaseEllipse || excite.Has("motion")) {
    o.excitation.motion = LoadEllipseMotion(excite.Child("motion"));
  }
  if (excite.Has("model_converged")) {
    const YamlReader m = excite.Child("model_converged");
    m.RejectUnknownKeys({"use_flag", "min_updates"});
    o.model_convergence.use_converged_flag =
        m.GetBool("use_flag", o.model_convergence.use_converged_flag);
    o.model_convergence.min_updates = m.GetInt("min_updates", o.model_convergence.min_updates);
  }
  if (reader.Has("reachability")) {
    const YamlReader r = reader.Child("reachability");
    r.RejectUnknownKeys({"min_target_depth", "position_tolerance", "rotation_tolerance_deg",
                         "limit_margin", "recheck_period"});
    ReachabilityOptions& reach = o.reachability;
    reach.min_target_depth = r.GetDouble("min_target_depth", reach.min_target_depth);
    reach.position_tolerance = r.GetDouble("position_tolerance", reach.position_tolerance);
    reach.rotation_tolerance =
        kRadiansPerDegree *
        r.GetDouble("rotation_tolerance_deg", reach.rotation_tolerance / kRadiansPerDegree);
    reach.limit_margin = r.GetDouble("limit_margin", reach.limit_margin);
    o.reach_recheck_period = r.GetDouble("recheck_period", o.reach_recheck_period);
  }
  reader.Check("", "valid controller options", [&] { o.Validate(); });
  return config;
}

std::string ControllerConfigToYaml(const ControllerConfig& config) {
  const PbvsControllerOptions& o = config.controller;
  const auto degrees = [](double radians) { return FormatYamlNumber(radians / kRadiansPerDegree); };
  const Vector3 rpy = RpyFromRotation(o.X_EO_desired.linear()) / kRadiansPerDegree;
  const EllipseMotion& motion = o.excitation.motion;
  std::ostringstream out;
  out << "robot: " << config.robot_path << "\n"
      << "camera: " << config.camera_path << "\n";
  if (!config.target_path.empty()) out << "target: " << config.target_path << "\n";
  out
      << "command_rate_hz: " << FormatYamlNumber(config.command_rate_hz) << "\n"
      << "status_rate_hz: " << FormatYamlNumber(config.status_rate_hz) << "\n"
      << "desired:\n"
      << "  X_EO: {translation: " << List(o.X_EO_desired.translation())
      << ", rpy_deg: " << List(rpy) << "}\n";
  if (o.gain.is_constant()) {
    out << "gain: {constant: " << FormatYamlNumber(o.gain.at_zero) << "}\n";
  } else {
    out << "gain: {at_zero: " << FormatYamlNumber(o.gain.at_zero)
        << ", at_infinity: " << FormatYamlNumber(o.gain.at_infinity)
        << ", slope_at_zero: " << FormatYamlNumber(o.gain.slope_at_zero) << "}\n";
  }
  out << "task_priority: "
      << (o.priority == PbvsPriority::kTranslationFirst ? "translation_first" : "none") << "\n";
  out << "align_before_approach_deg: " << degrees(o.align_before_approach) << "\n";
  out << "convergence: {translation: " << FormatYamlNumber(o.converged_translation)
      << ", rotation_deg: " << degrees(o.converged_rotation) << ", samples: " << o.converged_samples
      << "}\n"
      << "min_pose_features: " << o.min_pose_features << "\n"
      << "timeouts: {pose: " << FormatYamlNumber(o.pose_timeout)
      << ", robot_status: " << FormatYamlNumber(o.robot_status_timeout)
      << ", command_keepalive: " << FormatYamlNumber(o.command_keepalive) << "}\n"
      << "pose_period: {nominal: " << FormatYamlNumber(o.nominal_pose_period)
      << ", max: " << FormatYamlNumber(o.max_pose_period) << "}\n"
      << "limits: {velocity_factor: " << FormatYamlNumber(o.velocity_limit_factor)
      << ", position_margin: " << FormatYamlNumber(o.position_limit_margin)
      << ", command_base_tolerance: " << FormatYamlNumber(o.command_base_tolerance) << "}\n"
      << "excite:\n"
      << "  enabled: " << (o.excite ? "true" : "false") << "\n"
      << "  plan: " << ToString(o.excitation_plan) << "\n"
      << "  target: {parallax_deg: " << List(o.target_excitation.parallax / kRadiansPerDegree)
      << ", period: " << FormatYamlNumber(o.target_excitation.period)
      << ", ramp_time: " << FormatYamlNumber(o.target_excitation.ramp_time)
      << ", image_margin_px: " << FormatYamlNumber(o.target_excitation.image_margin_px)
      << ", min_separation_px: " << FormatYamlNumber(o.target_excitation.min_separation_px)
      << ", min_scale: " << FormatYamlNumber(o.target_excitation.min_scale)
      << ", shrink_factor: " << FormatYamlNumber(o.target_excitation.shrink_factor)
      << ", centre_speed: " << FormatYamlNumber(o.target_excitation.centre_speed)
      << ", replan_period: " << FormatYamlNumber(o.target_excitation.replan_period)
      << ", samples: " << o.target_excitation.samples << "}\n"
      << "  while_initialising: " << (o.excite_while_initialising ? "true" : "false") << "\n"
      << "  approach_time: " << FormatYamlNumber(o.excitation.approach_time) << "\n"
      << "  motion: {center: " << List(motion.center_B) << ", radii: " << List(motion.radii)
      << ", period: " << FormatYamlNumber(motion.period) << ", yaw_deg: " << degrees(motion.yaw)
      << "}\n"
      << "  model_converged: {use_flag: "
      << (o.model_convergence.use_converged_flag ? "true" : "false")
      << ", min_updates: " << o.model_convergence.min_updates << "}\n"
      << "reachability: {min_target_depth: " << FormatYamlNumber(o.reachability.min_target_depth)
      << ", position_tolerance: " << FormatYamlNumber(o.reachability.position_tolerance)
      << ", rotation_tolerance_deg: " << degrees(o.reachability.rotation_tolerance)
      << ", limit_margin: " << FormatYamlNumber(o.reachability.limit_margin)
      << ", recheck_period: " << FormatYamlNumber(o.reach_recheck_period) << "}\n";
  return out.str();
}

}  // namespace pbvs
