#include "experiment/scenario.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <system_error>

#include "config/estimator_config.h"
#include "config/motion_config.h"

namespace pbvs {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

CameraView LoadView(const YamlReader& reader) {
  reader.RejectUnknownKeys({"camera_position", "yaw_deg"});
  CameraView view;
  view.camera_position_B = reader.GetVector("camera_position", 3);
  view.yaw = kDegToRad * reader.GetDouble("yaw_deg", 0.0);
  return view;
}

// The path at `key` (relative to the scenario file), which must name an existing file.
std::string ReferencedFile(const YamlReader& reader, const std::string& key) {
  const std::string path = reader.GetPath(key);
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    reader.Fail(key, "the path of an existing config file", "'" + path + "', not a file");
  }
  return path;
}

void RequirePositive(const YamlReader& reader, const std::string& key, double value) {
  if (!(value > 0.0)) reader.Fail(key, "a number > 0", std::to_string(value));
}

ScenarioStart LoadStart(const YamlReader& reader) {
  reader.RejectUnknownKeys({"method", "model_std", "position_std", "angle_std_deg"});
  ScenarioStart start;
  const std::string method = reader.GetString("method", "estimator");
  const StartMethod methods[] = {StartMethod::kEstimatorConfig, StartMethod::kRough,
                                 StartMethod::kMidpoint, StartMethod::kPerturbedTruth};
  bool known = false;
  for (StartMethod candidate : methods) {
    if (method == ToString(candidate)) start.method = candidate, known = true;
  }
  if (!known) {
    reader.Fail("method", "estimator, rough, midpoint or perturbed_truth", "'" + method + "'");
  }
  start.model_std = reader.GetDouble("model_std", start.model_std);
  start.position_std = reader.GetDouble("position_std", start.position_std);
  start.angle_std = kDegToRad * reader.GetDouble("angle_std_deg", start.angle_std / kDegToRad);
  RequirePositive(reader, "model_std", start.model_std);
  if (start.position_std < 0.0) {
    reader.Fail("position_std", "a std >= 0 m", std::to_string(start.position_std));
  }
  if (start.angle_std < 0.0) {
    reader.Fail("angle_std_deg", "a std >= 0 deg", std::to_string(start.angle_std / kDegToRad));
  }
  return start;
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

void LoadBundleAdjustment(const YamlReader& reader, Scenario* s) {
  if (!reader.Has("bundle_adjustment")) return;
  const YamlReader ba = reader.Child("bundle_adjustment");
  ba.RejectUnknownKeys({"consumed_views", "all_images"});
  s->bundle_adjustment_consumed = ba.GetBool("consumed_views", false);
  s->bundle_adjustment_all = ba.GetBool("all_images", false);
}

SceneMotionFamily ParseFamily(const YamlReader& reader, const std::string& name) {
  for (SceneMotionFamily f : {SceneMotionFamily::kEllipse, SceneMotionFamily::kCone,
                              SceneMotionFamily::kJointSines}) {
    if (name == ToString(f)) return f;
  }
  reader.Fail("families", "'ellipse', 'cone' or 'joint_sines'", "'" + name + "'");
  return SceneMotionFamily::kEllipse;
}

SceneDistributionOptions LoadSceneDistribution(const YamlReader& r) {
  SceneDistributionOptions o;
  r.RejectUnknownKeys({"features", "extent", "max_height", "min_relief", "fov_deg",
                       "max_principal_offset", "max_camera_offset", "max_camera_tilt_deg",
                       "fill", "max_view_tilt_deg", "max_placement_offset", "parallax_deg",
                       "period", "status_rate_hz", "encoder_bits", "image_margin_px",
                       "families"});
  // [min, max] pairs.
  auto range = [&](const char* key, double* lo, double* hi) {
    if (!r.Has(key)) return;
    const Eigen::VectorXd v = r.GetVector(key, 2);
    *lo = v[0];
    *hi = v[1];
  };
  if (r.Has("features")) {
    const std::vector<int> v = r.GetIntList("features");
    if (v.size() != 2) r.Fail("features", "[min, max]", std::to_string(v.size()) + " numbers");
    o.min_features = v[0];
    o.max_features = v[1];
  }
  if (r.Has("encoder_bits")) {
    const std::vector<int> v = r.GetIntList("encoder_bits");
    if (v.size() != 2) r.Fail("encoder_bits", "[min, max]", std::to_string(v.size()) + " numbers");
    o.min_encoder_bits = v[0];
    o.max_encoder_bits = v[1];
  }
  range("extent", &o.min_extent, &o.max_extent);
  range("fov_deg", &o.min_fov_deg, &o.max_fov_deg);
  range("fill", &o.min_fill, &o.max_fill);
  range("parallax_deg", &o.min_parallax_deg, &o.max_parallax_deg);
  range("period", &o.min_period, &o.max_period);
  range("status_rate_hz", &o.min_status_rate, &o.max_status_rate);
  o.max_height = r.GetDouble("max_height", o.max_height);
  o.min_relief = r.GetDouble("min_relief", o.min_relief);
  o.max_principal_offset = r.GetDouble("max_principal_offset", o.max_principal_offset);
  o.max_camera_offset = r.GetDouble("max_camera_offset", o.max_camera_offset);
  o.max_camera_tilt_deg = r.GetDouble("max_camera_tilt_deg", o.max_camera_tilt_deg);
  o.max_view_tilt_deg = r.GetDouble("max_view_tilt_deg", o.max_view_tilt_deg);
  o.max_placement_offset = r.GetDouble("max_placement_offset", o.max_placement_offset);
  o.image_margin_px = r.GetDouble("image_margin_px", o.image_margin_px);
  if (r.Has("families")) {
    // "ellipse, cone, joint_sines": a comma-separated list.
    o.families.clear();
    std::stringstream names(r.GetString("families"));
    for (std::string name; std::getline(names, name, ',');) {
      name.erase(0, name.find_first_not_of(' '));
      name.erase(name.find_last_not_of(' ') + 1);
      o.families.push_back(ParseFamily(r, name));
    }
  }
  r.Check("", "a valid scene distribution", [&] { o.Validate(); });
  return o;
}

}  // namespace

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
  reader.RejectUnknownKeys({"name", "description", "kind", "camera", "robot", "target",
                            "estimator", "world", "noise", "trials", "seed", "two_view",
                            "dekf"});
  Scenario s;
  s.file = reader.file();
  s.name = reader.GetString("name");
  s.description = reader.GetString("description", "");
  const std::string kind = reader.GetString("kind");
  if (kind == "two_view") {
    s.kind = ScenarioKind::kTwoView;
  } else if (kind == "dekf") {
    s.kind = ScenarioKind::kDecoupledEkf;
  } else {
    reader.Fail("kind", "'two_view' or 'dekf'", "'" + kind + "'");
  }
  s.camera = LoadCameraConfig(ReferencedFile(reader, "camera"));
  s.robot = LoadRobotConfig(ReferencedFile(reader, "robot"));
  s.target = LoadTargetConfig(ReferencedFile(reader, "target"));
  s.estimator = LoadEstimatorOptions(ReferencedFile(reader, "estimator"));

  const YamlReader world = reader.Child("world");
  world.RejectUnknownKeys({"X_BO"});
  s.X_BO = world.GetPose("X_BO");

  s.pixel_noise_std = s.camera.pixel_noise_std;
  s.encoder_resolution = s.robot.encoder_resolution;
  if (reader.Has("noise")) {
    const YamlReader noise = reader.Child("noise");
    noise.RejectUnknownKeys({"pixel_std", "encoder_resolution"});
    s.pixel_noise_std = noise.GetDouble("pixel_std", s.pixel_noise_std);
    s.encoder_resolution = noise.GetDouble("encoder_resolution", s.encoder_resolution);
    if (s.pixel_noise_std < 0.0) {
      noise.Fail("pixel_std", "a std >= 0 px", std::to_string(s.pixel_noise_std));
    }
    if (s.encoder_resolution < 0.0) {
      noise.Fail("encoder_resolution", "a step >= 0 rad", std::to_string(s.encoder_resolution));
    }
  }
  s.trials = reader.GetInt("trials", 1);
  if (s.trials < 1) reader.Fail("trials", "at least 1", std::to_string(s.trials));
  const int seed = reader.GetInt("seed", 1);
  if (seed < 0) reader.Fail("seed", "an integer >= 0", std::to_string(seed));
  s.seed = static_cast<uint64_t>(seed);

  if (s.kind == ScenarioKind::kTwoView) {
    const YamlReader two_view = reader.Child("two_view");
    two_view.RejectUnknownKeys({"views"});
    const std::vector<YamlReader> views = two_view.Sequence("views");
    if (views.size() != 2) {
      two_view.Fail("views", "exactly 2 views (k = 1, k = 2)", std::to_string(views.size()));
    }
    for (const YamlReader& view : views) s.views.push_back(LoadView(view));
  } else {
    const YamlReader dekf = reader.Child("dekf");
    dekf.RejectUnknownKeys({"duration", "camera_rate", "motion", "evaluation", "start",
                            "estimators", "bundle_adjustment", "scene_distribution", "loss"});
    s.duration = dekf.GetDouble("duration", s.duration);
    s.camera_rate = dekf.GetDouble("camera_rate", s.camera_rate);
    RequirePositive(dekf, "duration", s.duration);
    RequirePositive(dekf, "camera_rate", s.camera_rate);
    s.motion = LoadEllipseMotion(dekf.Child("motion"));
    if (dekf.Has("evaluation")) {
      const YamlReader evaluation = dekf.Child("evaluation");
      evaluation.RejectUnknownKeys({"converge_rms", "converge_within", "final_rms",
                                    "pose_error_after", "divergence_rms", "history_interval"});
      ScenarioEvaluation& e = s.evaluation;
      e.converge_rms = evaluation.GetDouble("converge_rms", e.converge_rms);
      e.converge_within = evaluation.GetDouble("converge_within", e.converge_within);
      e.final_rms = evaluation.GetDouble("final_rms", e.final_rms);
      e.pose_error_after = evaluation.GetDouble("pose_error_after", e.pose_error_after);
      e.divergence_rms = evaluation.GetDouble("divergence_rms", e.divergence_rms);
      e.history_interval = evaluation.GetDouble("history_interval", e.history_interval);
      RequirePositive(evaluation, "divergence_rms", e.divergence_rms);
      RequirePositive(evaluation, "history_interval", e.history_interval);
      RequirePositive(evaluation, "converge_rms", e.converge_rms);
      RequirePositive(evaluation, "final_rms", e.final_rms);
      if (e.pose_error_after >= s.duration) {
        evaluation.Fail("pose_error_after", "a time before the end of the run (duration)",
                        std::to_string(e.pose_error_after));
      }
    } else if (s.evaluation.pose_error_after >= s.duration) {
      // Without this the pose errors would be averaged over no frames at all.
      dekf.Fail("duration",
                "a run longer than evaluation.pose_error_after (default " +
                    std::to_string(s.evaluation.pose_error_after) + " s)",
                std::to_string(s.duration));
    }
    if (dekf.Has("start")) s.start = LoadStart(dekf.Child("start"));
    if (dekf.Has("loss")) {
      const YamlReader loss = dekf.Child("loss");
      loss.RejectUnknownKeys({"at", "duration", "judge_after"});
      s.loss.at = loss.GetDouble("at", s.loss.at);
      s.loss.duration = loss.GetDouble("duration", s.loss.duration);
      s.loss.judge_after = loss.GetDouble("judge_after", s.loss.judge_after);
      RequirePositive(loss, "duration", s.loss.duration);
      RequirePositive(loss, "judge_after", s.loss.judge_after);
      if (!(s.loss.at > 0.0) || s.loss.at + s.loss.duration + s.loss.judge_after >= s.duration) {
        loss.Fail("at", "a loss that starts after 0 s and, with duration and judge_after, ends "
                        "before the end of the run (" + std::to_string(s.duration) + " s)",
                  std::to_string(s.loss.at));
      }
    }
    LoadBundleAdjustment(dekf, &s);
    if (dekf.Has("scene_distribution")) {
      s.scene_distribution = LoadSceneDistribution(dekf.Child("scene_distribution"));
    }
    LoadEstimators(dekf, &s);
  }
  return s;
}

}  // namespace pbvs
