#include "sim/closed_loop/closed_loop_scenario.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

#include "sim/camera/camera_sim_config.h"
#include "config/yaml_format.h"
#include "geometry/roll_pitch_yaw.h"

namespace pbvs {
namespace {

constexpr double kRadiansPerDegree = M_PI / 180.0;
constexpr int kMaxPlacementDraws = 1000;
// The lowest feature of a random target stands this far above the table (m).
constexpr double kPostClearance = 0.005;

// [lo, hi] from a two-number list.
Eigen::Vector2d GetRange(const YamlReader& reader, const std::string& key,
                         const Eigen::Vector2d& default_value) {
  if (!reader.Has(key)) return default_value;
  const Eigen::VectorXd range = reader.GetVector(key, 2);
  if (!(range[0] <= range[1])) {
    reader.Fail(key, "[lo, hi] with lo <= hi",
                "[" + FormatYamlNumber(range[0]) + ", " + FormatYamlNumber(range[1]) + "]");
  }
  return range;
}

}  // namespace

ClosedLoopScenario LoadClosedLoopScenario(const std::string& path) {
  return LoadClosedLoopScenario(YamlReader::FromFile(path));
}

ClosedLoopScenario LoadClosedLoopScenario(const YamlReader& reader) {
  reader.RejectUnknownKeys({"name", "description", "kind", "duration", "robot_sim",
                            "camera_sim", "tracker", "estimator", "controller", "in_process"});
  const std::string kind = reader.GetString("kind");
  if (kind != "closed_loop") reader.Fail("kind", "'closed_loop'", "'" + kind + "'");
  ClosedLoopScenario scenario;
  scenario.file = reader.file();
  scenario.name = reader.GetString("name");
  scenario.description = reader.GetString("description", "");
  ClosedLoopSetup& setup = scenario.setup;
  setup.robot_sim = LoadRobotSimConfig(reader.GetPath("robot_sim"));
  const CameraSimConfig camera_sim = LoadCameraSimConfig(reader.GetPath("camera_sim"));
  setup.estimator = LoadEstimatorNodeConfig(reader.GetPath("estimator"));
  setup.controller = LoadControllerConfig(reader.GetPath("controller"));
  setup.camera = camera_sim.camera;
  setup.target = camera_sim.scene.target;
  setup.X_BO = camera_sim.scene.X_BO;
  setup.frame_rate = camera_sim.frame_rate;
  setup.duration = reader.GetDouble("duration", 60.0);
  setup.feature_camera.pixel_noise_std = camera_sim.camera.pixel_noise_std;

  if (reader.Has("in_process")) {
    const YamlReader in = reader.Child("in_process");
    in.RejectUnknownKeys({"trials", "seed", "duration", "X_BO", "pixel_noise_std",
                          "feature_latency", "border_px", "min_gap_px", "placement", "target"});
    if (in.Has("X_BO")) setup.X_BO = in.GetPose("X_BO");
    scenario.trials = in.GetInt("trials", scenario.trials);
    if (scenario.trials < 1) in.Fail("trials", "an integer >= 1", std::to_string(scenario.trials));
    const int seed = in.GetInt("seed", static_cast<int>(scenario.seed));
    if (seed < 0) in.Fail("seed", "an integer >= 0", std::to_string(seed));
    scenario.seed = static_cast<uint64_t>(seed);
    setup.duration = in.GetDouble("duration", setup.duration);
    FeatureCameraOptions& camera = setup.feature_camera;
    camera.pixel_noise_std = in.GetDouble("pixel_noise_std", camera.pixel_noise_std);
    camera.border_px = in.GetDouble("border_px", camera.border_px);
    camera.min_gap_px = in.GetDouble("min_gap_px", camera.min_gap_px);
    setup.feature_latency = in.GetDouble("feature_latency", setup.feature_latency);
    if (in.Has("placement")) {
      const YamlReader placement = in.Child("placement");
      placement.RejectUnknownKeys({"random", "yaw_deg", "border_px"});
      scenario.random_placement = placement.GetBool("random", true);
      scenario.placement_border_px = placement.GetDouble(
          "border_px", setup.controller.controller.target_excitation.image_margin_px);
      if (!(scenario.placement_border_px >= 0.0)) {
        placement.Fail("border_px", "a number >= 0 px",
                       FormatYamlNumber(scenario.placement_border_px));
      }
      const Eigen::Vector2d yaw = GetRange(placement, "yaw_deg", Eigen::Vector2d(-180, 180));
      scenario.min_yaw = kRadiansPerDegree * yaw[0];
      scenario.max_yaw = kRadiansPerDegree * yaw[1];
    }
    if (in.Has("target")) {
      const YamlReader target = in.Child("target");
      target.RejectUnknownKeys(
          {"random", "features", "extent", "max_height", "min_depth", "desired_fill"});
      scenario.random_target = target.GetBool("random", true);
      RandomTargetOptions& o = scenario.target;
      if (target.Has("features")) {
        const std::vector<int> features = target.GetIntList("features");
        if (features.size() != 2) {
          target.Fail("features", "[min, max] feature counts",
                      std::to_string(features.size()) + " numbers");
        }
        o.min_features = features[0];
        o.max_features = features[1];
      }
      const Eigen::Vector2d extent =
          GetRange(target, "extent", Eigen::Vector2d(o.min_extent, o.max_extent));
      o.min_extent = extent[0];
      o.max_extent = extent[1];
      o.max_height = target.GetDouble("max_height", o.max_height);
      o.min_depth = target.GetDouble("min_depth", o.min_depth);
      target.Check("", "valid random-target options", [&] { o.Validate(); });
      scenario.desired_fill = target.GetDouble("desired_fill", scenario.desired_fill);
      if (!(scenario.desired_fill > 0.0 && scenario.desired_fill <= 1.0)) {
        target.Fail("desired_fill", "a share in (0, 1]", FormatYamlNumber(scenario.desired_fill));
      }
    }
  }
  reader.Check("", "a valid closed-loop setup", [&] { setup.Validate(); });
  return scenario;
}

ClosedLoopSetup TrialSetup(const ClosedLoopScenario& scenario, int trial) {
  ClosedLoopSetup setup = scenario.setup;
  setup.seed = scenario.seed + static_cast<uint64_t>(trial);
  // The scene's draws have their own stream, so the pixel noise (seeded by setup.seed) of a
  // trial is the same whatever the scene options.
  std::seed_seq scene_seed{setup.seed, uint64_t{0x5ce4e}};
  std::mt19937_64 rng(scene_seed);
  if (scenario.random_target) {
    setup.target = RandomTarget(scenario.target, &rng);
    setup.estimator.target = setup.target;  // labels, frame and dot sizes; not the points
    std::map<int, double>& diameters = setup.controller.controller.dot_diameters;
    diameters.clear();
    for (size_t j = 0; j < setup.target.labels.size(); ++j) {
      diameters[setup.target.labels[j]] = setup.target.dot_diameters[j];
    }
    setup.controller.controller.X_EO_desired =
        DesiredPoseAbove(setup.target, setup.controller.camera.intrinsics,
                         setup.controller.camera.X_EC, scenario.desired_fill);
    const double lowest = setup.target.points_O.row(2).minCoeff();
    Vector3 p_BO = setup.X_BO.translation();
    p_BO.z() = setup.estimator.estimator.target_plane_height + kPostClearance +
               std::max(0.0, -lowest);
    setup.X_BO.translation() = p_BO;
  }
  if (scenario.random_placement) {
    const SerialArm arm(setup.robot_sim.options.robot.arm);
    const Pose X_BE_home = arm.ForwardKinematics(setup.robot_sim.options.StartPosition());
    const Pose X_BC_home = X_BE_home * setup.camera.X_EC;
    const double z = setup.X_BO.translation().z();
    const Eigen::Vector4d box = ViewFootprint(setup.camera.intrinsics, X_BC_home, z);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    bool placed = false;
    for (int draw = 0; draw < kMaxPlacementDraws && !placed; ++draw) {
      const double yaw = scenario.min_yaw + (scenario.max_yaw - scenario.min_yaw) * unit(rng);
      const Vector3 p_BO(box[0] + (box[1] - box[0]) * unit(rng),
                         box[2] + (box[3] - box[2]) * unit(rng), z);
      const Pose X_BO = MakePose(RotationFromRpy(Vector3(yaw, 0.0, 0.0)), p_BO);
      FeatureCameraOptions home_view = setup.feature_camera;
      home_view.border_px = std::max(home_view.border_px, scenario.placement_border_px);
      const FeatureCamera camera(setup.camera.intrinsics, setup.camera.X_EC, setup.target, X_BO,
                                 home_view, 0);
      const FeatureVisibility seen = camera.See(X_BE_home);
      placed = std::all_of(seen.found.begin(), seen.found.end(), [](bool f) { return f; });
      if (placed) setup.X_BO = X_BO;
    }
    if (!placed) {
      throw std::runtime_error(scenario.file + ": trial " + std::to_string(trial) +
                               ": no placement with the whole target in the home view in " +
                               std::to_string(kMaxPlacementDraws) + " draws");
    }
  }
  return setup;
}

}  // namespace pbvs
