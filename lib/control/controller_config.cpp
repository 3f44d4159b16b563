#include "control/controller_config.h"

#include <cmath>
#include <stdexcept>

#include "config/motion_config.h"
#include "config/yaml_fields.h"
#include "config/yaml_format.h"

namespace pbvs {
namespace {

void CheckRate(const YamlReader& reader, const char* key, double rate) {
  if (!(rate >= 10.0 && rate <= 1000.0)) {
    reader.Fail(key, "a rate in [10, 1000] Hz (the robot holds after 0.1 s without commands)",
                FormatYamlNumber(rate));
  }
}

// The gain is one of two forms, told apart by their keys: {constant: k} or the adaptive
// {at_zero, at_infinity, slope_at_zero} (pbvs_law.h).
void ReadGain(const YamlReader& reader, PbvsGain* gain) {
  if (!reader.Has("gain")) return;
  const YamlReader g = reader.Child("gain");
  g.RejectUnknownKeys({"constant", "at_zero", "at_infinity", "slope_at_zero"});
  if (g.Has("constant")) {
    if (g.Has("at_zero") || g.Has("at_infinity") || g.Has("slope_at_zero")) {
      g.Fail("constant", "either 'constant' or the adaptive at_zero, at_infinity, slope_at_zero",
             "both");
    }
    *gain = PbvsGain::Constant(g.GetDouble("constant"));
  } else {
    gain->at_zero = g.GetDouble("at_zero", gain->at_zero);
    gain->at_infinity = g.GetDouble("at_infinity", gain->at_infinity);
    gain->slope_at_zero = g.GetDouble("slope_at_zero", gain->slope_at_zero);
  }
  g.Check("", "a valid gain", [&] { gain->Validate(); });
}

std::string GainYaml(const PbvsGain& gain) {
  if (gain.is_constant()) return "{constant: " + FormatYamlNumber(gain.at_zero) + "}";
  return "{at_zero: " + FormatYamlNumber(gain.at_zero) +
         ", at_infinity: " + FormatYamlNumber(gain.at_infinity) +
         ", slope_at_zero: " + FormatYamlNumber(gain.slope_at_zero) + "}";
}

}  // namespace

// Each options struct's keys, once (config/yaml_fields.h). Angles are rad in the structs and
// deg in the file.
template <typename Archive>
void Serialize(Archive* a, TargetExcitationOptions* o) {
  a->VisitScaled("parallax_deg", &o->parallax, kRadiansPerDegree);
  a->Visit("period", &o->period);
  a->Visit("ramp_time", &o->ramp_time);
  a->Visit("image_margin_px", &o->image_margin_px);
  a->Visit("min_separation_px", &o->min_separation_px);
  a->Visit("min_scale", &o->min_scale);
  a->Visit("shrink_factor", &o->shrink_factor);
  a->Visit("centre_speed", &o->centre_speed);
  a->Visit("depth_amplitude", &o->depth_amplitude);
  a->Visit("aim_amplitude", &o->aim_amplitude);
  a->VisitScaled("roll_amplitude_deg", &o->roll_amplitude, kRadiansPerDegree);
  a->Visit("replan_period", &o->replan_period);
  a->Visit("samples", &o->samples);
}

// The controller's keys; robot, camera, target and bus are files, gain has two forms.
template <typename Archive>
void Serialize(Archive* a, ControllerConfig* c) {
  PbvsControllerOptions* o = &c->controller;
  a->Visit("command_rate_hz", &c->command_rate_hz);
  a->Visit("status_rate_hz", &c->status_rate_hz);
  a->VisitSection("desired", [o](auto* s) { s->VisitPose("X_EO", &o->X_EO_desired); },
                  Presence::kRequired);
  a->VisitEnum("task_priority", &o->priority,
               EnumNames<PbvsPriority>{{PbvsPriority::kTranslationFirst, "translation_first"},
                                       {PbvsPriority::kNone, "none"}});
  a->VisitScaled("align_before_approach_deg", &o->align_before_approach, kRadiansPerDegree);
  a->VisitSection("convergence", [o](auto* s) {
    s->Visit("translation", &o->converged_translation);
    s->VisitScaled("rotation_deg", &o->converged_rotation, kRadiansPerDegree);
    s->Visit("samples", &o->converged_samples);
  });
  a->Visit("min_pose_features", &o->min_pose_features);
  a->VisitSection("timeouts", [o](auto* s) {
    s->Visit("pose", &o->pose_timeout);
    s->Visit("robot_status", &o->robot_status_timeout);
    s->Visit("command_keepalive", &o->command_keepalive);
  });
  a->VisitSection("pose_period", [o](auto* s) {
    s->Visit("nominal", &o->nominal_pose_period);
    s->Visit("max", &o->max_pose_period);
  });
  a->VisitSection("limits", [o](auto* s) {
    s->Visit("velocity_factor", &o->velocity_limit_factor);
    s->Visit("position_margin", &o->position_limit_margin);
    s->Visit("command_base_tolerance", &o->command_base_tolerance);
  });
  a->VisitSection(
      "excite",
      [o](auto* s) {
        s->Visit("enabled", &o->excite);
        s->VisitEnum("plan", &o->excitation_plan,
                     EnumNames<ExcitationPlanKind>{{ExcitationPlanKind::kTarget, "target"},
                                                   {ExcitationPlanKind::kBaseEllipse, "base_ellipse"}});
        s->VisitChild("target", &o->target_excitation, "valid target-excitation options");
        s->Visit("while_initialising", &o->excite_while_initialising);
        s->Visit("approach_time", &o->excitation.approach_time);
        // Its ranges are checked at their keys by CheckEllipseMotion, below.
        s->VisitSection("motion", [o](auto* m) { Serialize(m, &o->excitation.motion); });
        s->VisitSection("model_converged", [o](auto* m) {
          m->Visit("use_flag", &o->model_convergence.use_converged_flag);
          m->Visit("min_updates", &o->model_convergence.min_updates);
        });
      },
      Presence::kRequired);
  a->VisitSection("reachability", [o](auto* s) {
    s->Visit("min_target_depth", &o->reachability.min_target_depth);
    s->Visit("position_tolerance", &o->reachability.position_tolerance);
    s->VisitScaled("rotation_tolerance_deg", &o->reachability.rotation_tolerance,
                   kRadiansPerDegree);
    s->Visit("limit_margin", &o->reachability.limit_margin);
    s->VisitScaled("max_released_rotation_deg", &o->reachability.max_released_rotation,
                   kRadiansPerDegree);
    s->Visit("recheck_period", &o->reach_recheck_period);
  });
}

ControllerConfig LoadControllerConfig(const std::string& path) {
  return LoadControllerConfig(YamlReader::FromFile(path));
}

ControllerConfig LoadControllerConfig(const YamlReader& reader) {
  ControllerConfig config;
  ReadYamlFields(reader, &config, {"bus", "robot", "camera", "target", "gain"});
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
  CheckRate(reader, "command_rate_hz", config.command_rate_hz);
  CheckRate(reader, "status_rate_hz", config.status_rate_hz);
  ReadGain(reader, &o.gain);
  // The paper's ellipse is a plan of its own: it needs its motion.
  const YamlReader excite = reader.Child("excite");
  if (o.excitation_plan == ExcitationPlanKind::kBaseEllipse || excite.Has("motion")) {
    CheckEllipseMotion(excite.Child("motion"), o.excitation.motion);  // absent: says so
  }
  reader.Check("", "valid controller options", [&] { o.Validate(); });
  return config;
}

std::string ControllerConfigToYaml(const ControllerConfig& config) {
  std::string text = "robot: " + config.robot_path + "\ncamera: " + config.camera_path + "\n";
  if (!config.target_path.empty()) text += "target: " + config.target_path + "\n";
  return text + "gain: " + GainYaml(config.controller.gain) + "\n" + WriteYamlFields(config);
}

}  // namespace pbvs
