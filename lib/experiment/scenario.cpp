#include "experiment/scenario.h"

#include <cmath>
#include <filesystem>
#include <string>
#include <system_error>

#include "config/estimator_config.h"
#include "config/motion_config.h"
#include "config/yaml_fields.h"
#include "config/yaml_format.h"

namespace pbvs {
namespace {

const auto kPositive = [](double value) { return value > 0.0; };
const auto kNonNegative = [](double value) { return value >= 0.0; };

const EnumNames<StartMethod> kStartMethods = {
    {StartMethod::kEstimatorConfig, "estimator"},
    {StartMethod::kRough, "rough"},
    {StartMethod::kMidpoint, "midpoint"},
    {StartMethod::kPerturbedTruth, "perturbed_truth"}};

// The path at `key` (relative to the scenario file), which must name an existing file.
std::string ReferencedFile(const YamlReader& reader, const std::string& key) {
  const std::string path = reader.GetPath(key);
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    reader.Fail(key, "the path of an existing config file", "'" + path + "', not a file");
  }
  return path;
}

// An entry of `estimators`: a method name ("dekf"), or {name, method, estimator: FILE}.
ScenarioEstimator LoadScenarioEstimator(const YamlReader& entry,
                                        const EstimatorOptions& default_options) {
  entry.RejectUnknownKeys({"name", "method", "estimator"});
  ScenarioEstimator estimator;
  const std::string method = entry.GetString("method");
  entry.Check("method", "an estimator method",
              [&] { estimator.method = ParseEstimatorMethod(method); });
  estimator.name = entry.GetString("name", method);
  estimator.options = entry.Has("estimator")
                          ? LoadEstimatorOptions(ReferencedFile(entry, "estimator"))
                          : default_options;
  return estimator;
}

void LoadEstimators(const YamlReader& reader, Scenario* s) {
  if (!reader.Has("estimators")) {
    s->estimators = {{"dekf", EstimatorMethod::kDecoupled, s->estimator},
                     {"ideal_model", EstimatorMethod::kIdealModel, s->estimator}};
    return;
  }
  for (const YamlReader& entry : reader.Sequence("estimators")) {
    s->estimators.push_back(LoadScenarioEstimator(entry, s->estimator));
    for (size_t i = 0; i + 1 < s->estimators.size(); ++i) {
      if (s->estimators[i].name == s->estimators.back().name) {
        entry.Fail("name", "a name no other estimator of the scenario has",
                   "'" + s->estimators.back().name + "' twice");
      }
    }
  }
  if (s->estimators.empty()) reader.Fail("estimators", "at least one estimator", "none");
  bool has_primary = false;
  for (const ScenarioEstimator& e : s->estimators) {
    has_primary = has_primary || e.method == EstimatorMethod::kDecoupled;
  }
  if (!has_primary && (s->bundle_adjustment_consumed)) {
    reader.Fail("estimators", "a dekf estimator (its consumed views feed the bundle adjustment)",
                "none of method dekf");
  }
}

}  // namespace

// Each struct's keys, once (config/yaml_fields.h). Angles are rad in the structs, deg in
// the file.
template <typename Archive>
void Serialize(Archive* a, CameraView* v) {
  a->Visit("camera_position", &v->camera_position_B, Presence::kRequired);
  a->VisitScaled("yaw_deg", &v->yaw, kRadiansPerDegree);
}

template <typename Archive>
void Serialize(Archive* a, ScenarioStart* o) {
  a->VisitEnum("method", &o->method, kStartMethods);
  a->VisitChecked("model_std", &o->model_std, "a number > 0", kPositive);
  a->VisitChecked("position_std", &o->position_std, "a std >= 0 m", kNonNegative);
  a->VisitScaled("angle_std_deg", &o->angle_std, kRadiansPerDegree);  // >= 0: the loader
}

template <typename Archive>
void Serialize(Archive* a, ScenarioEvaluation* e) {
  a->VisitChecked("converge_rms", &e->converge_rms, "a number > 0", kPositive);
  a->Visit("converge_within", &e->converge_within);
  a->VisitChecked("final_rms", &e->final_rms, "a number > 0", kPositive);
  a->Visit("pose_error_after", &e->pose_error_after);  // < duration: the loader
  a->VisitChecked("divergence_rms", &e->divergence_rms, "a number > 0", kPositive);
  a->VisitChecked("history_interval", &e->history_interval, "a number > 0", kPositive);
}

template <typename Archive>
void Serialize(Archive* a, FeatureLoss* l) {
  a->Visit("at", &l->at);  // inside the run: the loader
  a->VisitChecked("duration", &l->duration, "a number > 0", kPositive);
  a->VisitChecked("judge_after", &l->judge_after, "a number > 0", kPositive);
}

template <typename Archive>
void Serialize(Archive* a, SceneDistributionOptions* o) {
  a->VisitRange("features", &o->min_features, &o->max_features);
  a->VisitRange("extent", &o->min_extent, &o->max_extent);
  a->Visit("max_height", &o->max_height);
  a->Visit("min_relief", &o->min_relief);
  a->VisitRange("fov_deg", &o->min_fov_deg, &o->max_fov_deg);
  a->Visit("max_principal_offset", &o->max_principal_offset);
  a->Visit("max_camera_offset", &o->max_camera_offset);
  a->Visit("max_camera_tilt_deg", &o->max_camera_tilt_deg);
  a->VisitRange("fill", &o->min_fill, &o->max_fill);
  a->Visit("max_view_tilt_deg", &o->max_view_tilt_deg);
  a->Visit("max_placement_offset", &o->max_placement_offset);
  a->VisitRange("parallax_deg", &o->min_parallax_deg, &o->max_parallax_deg);
  a->VisitRange("period", &o->min_period, &o->max_period);
  a->VisitRange("status_rate_hz", &o->min_status_rate, &o->max_status_rate);
  a->VisitRange("encoder_bits", &o->min_encoder_bits, &o->max_encoder_bits);
  a->Visit("image_margin_px", &o->image_margin_px);
  a->VisitEnumList("families", &o->families,
                   EnumNames<SceneMotionFamily>{{SceneMotionFamily::kEllipse, "ellipse"},
                                                {SceneMotionFamily::kCone, "cone"},
                                                {SceneMotionFamily::kJointSines, "joint_sines"}});
}

// The scenario's own keys. camera, robot, target and estimator are files and `estimators`
// refers to files, so the loader reads those; the section of the other kind is optional.
template <typename Archive>
void Serialize(Archive* a, Scenario* s) {
  a->Visit("name", &s->name, Presence::kRequired);
  a->Visit("description", &s->description);
  a->VisitEnum("kind", &s->kind,
               EnumNames<ScenarioKind>{{ScenarioKind::kTwoView, "two_view"},
                                       {ScenarioKind::kDecoupledEkf, "dekf"}},
               Presence::kRequired);
  a->VisitSection("world", [s](auto* w) { w->VisitPose("X_BO", &s->X_BO); },
                  Presence::kRequired);
  a->VisitSection("noise", [s](auto* n) {
    n->VisitChecked("pixel_std", &s->pixel_noise_std, "a std >= 0 px", kNonNegative);
    n->VisitChecked("encoder_resolution", &s->encoder_resolution, "a step >= 0 rad",
                    kNonNegative);
  });
  a->VisitChecked("trials", &s->trials, "at least 1", [](int n) { return n >= 1; });
  a->Visit("seed", &s->seed);
  const auto when = [s](ScenarioKind kind) {
    return s->kind == kind ? Presence::kRequired : Presence::kOptional;
  };
  a->VisitSection("two_view", [s](auto* t) {
    t->VisitSequence("views", &s->views, Presence::kRequired);  // exactly 2: the loader
  }, when(ScenarioKind::kTwoView));
  a->VisitSection("dekf", [s](auto* d) {
    d->VisitChecked("duration", &s->duration, "a number > 0", kPositive);
    d->VisitChecked("camera_rate", &s->camera_rate, "a number > 0", kPositive);
    d->VisitSection("motion", [s](auto* m) { Serialize(m, &s->motion); }, Presence::kRequired);
    d->VisitSection("evaluation", [s](auto* e) { Serialize(e, &s->evaluation); });
    d->VisitSection("start", [s](auto* st) { Serialize(st, &s->start); });
    d->VisitSection("loss", [s](auto* l) { Serialize(l, &s->loss); });
    d->VisitSection("bundle_adjustment", [s](auto* b) {
      b->Visit("consumed_views", &s->bundle_adjustment_consumed);
      b->Visit("all_images", &s->bundle_adjustment_all);
    });
    d->VisitChild("scene_distribution", &s->scene_distribution, "a valid scene distribution");
  }, when(ScenarioKind::kDecoupledEkf), {"estimators"});
}

const char* ToString(StartMethod method) {
  switch (method) {
    case StartMethod::kEstimatorConfig:
      return "estimator";
    case StartMethod::kRough:
      return "rough";
    case StartMethod::kMidpoint:
      return "midpoint";
    case StartMethod::kPerturbedTruth:
      return "perturbed_truth";
  }
  return "unknown";
}

Scenario LoadScenario(const std::string& path) {
  Scenario s = LoadScenario(YamlReader::FromFile(path));
  s.file = path;
  return s;
}

Scenario LoadScenario(const YamlReader& reader) {
  Scenario s;
  s.file = reader.file();
  s.camera = LoadCameraConfig(ReferencedFile(reader, "camera"));
  s.robot = LoadRobotConfig(ReferencedFile(reader, "robot"));
  s.target = LoadTargetConfig(ReferencedFile(reader, "target"));
  s.estimator = LoadEstimatorOptions(ReferencedFile(reader, "estimator"));
  // The noise defaults to the camera's and the robot's own.
  s.pixel_noise_std = s.camera.pixel_noise_std;
  s.encoder_resolution = s.robot.encoder_resolution;
  ReadYamlFields(reader, &s, {"camera", "robot", "target", "estimator"});

  // What spans keys.
  if (s.kind == ScenarioKind::kTwoView) {
    const YamlReader two_view = reader.Child("two_view");
    if (s.views.size() != 2) {
      two_view.Fail("views", "exactly 2 views (k = 1, k = 2)", std::to_string(s.views.size()));
    }
    return s;
  }
  const YamlReader dekf = reader.Child("dekf");
  CheckEllipseMotion(dekf.Child("motion"), s.motion);
  if (dekf.Has("evaluation")) {
    if (s.evaluation.pose_error_after >= s.duration) {
      dekf.Child("evaluation")
          .Fail("pose_error_after", "a time before the end of the run (duration)",
                FormatYamlNumber(s.evaluation.pose_error_after));
    }
  } else if (s.evaluation.pose_error_after >= s.duration) {
    // Without this the pose errors would be averaged over no frames at all.
    dekf.Fail("duration",
              "a run longer than evaluation.pose_error_after (default " +
                  FormatYamlNumber(s.evaluation.pose_error_after) + " s)",
              FormatYamlNumber(s.duration));
  }
  if (dekf.Has("start") && s.start.angle_std < 0.0) {
    dekf.Child("start").Fail("angle_std_deg", "a std >= 0 deg",
                             FormatYamlNumber(s.start.angle_std / kRadiansPerDegree));
  }
  if (dekf.Has("loss") &&
      (!(s.loss.at > 0.0) || s.loss.at + s.loss.duration + s.loss.judge_after >= s.duration)) {
    dekf.Child("loss").Fail("at",
                            "a loss that starts after 0 s and, with duration and judge_after, "
                            "ends before the end of the run (" + FormatYamlNumber(s.duration) +
                                " s)",
                            FormatYamlNumber(s.loss.at));
  }
  LoadEstimators(dekf, &s);
  return s;
}

}  // namespace pbvs
