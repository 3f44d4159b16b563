#include "sim/closed_loop/closed_loop_scenario.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

#include "sim/camera/camera_sim_config.h"
#include "config/yaml_fields.h"
#include "config/yaml_format.h"
#include "geometry/roll_pitch_yaw.h"

namespace pbvs {
namespace {

constexpr int kMaxPlacementDraws = 1000;
// The lowest feature of a random target stands this far above the table (m).
constexpr double kPostClearance = 0.005;

// A unit vector drawn uniformly on the sphere.
Vector3 RandomDirection(std::mt19937_64* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Vector3 v;
  do {
    v = Vector3(normal(*rng), normal(*rng), normal(*rng));
  } while (v.norm() < 1e-9);
  return v.normalized();
}

}  // namespace

// The scenario's own keys, declared once (config/yaml_fields.h); the config files and "kind"
// are the loader's. Every default is the loaded configs' (set before the read).
template <typename Archive>
void Serialize(Archive* a, ClosedLoopScenario* s) {
  ClosedLoopSetup& setup = s->setup;
  a->Visit("name", &s->name, Presence::kRequired);
  a->Visit("description", &s->description);
  a->Visit("duration", &setup.duration);
  a->VisitSection("in_process", [s, &setup](auto* in) {
    in->VisitChecked("trials", &s->trials, "an integer >= 1", [](int n) { return n >= 1; });
    in->Visit("seed", &s->seed);
    in->Visit("duration", &setup.duration);
    in->VisitPose("X_BO", &setup.X_BO, Presence::kOptional);
    in->Visit("pixel_noise_std", &setup.feature_camera.pixel_noise_std);
    in->Visit("feature_latency", &setup.feature_latency);
    in->Visit("border_px", &setup.feature_camera.border_px);
    in->Visit("min_gap_px", &setup.feature_camera.min_gap_px);
    in->VisitSection("placement", [s](auto* placement) {
      placement->Visit("random", &s->random_placement);
      placement->VisitRange("yaw_deg", &s->min_yaw_deg, &s->max_yaw_deg);
      placement->VisitChecked("border_px", &s->placement_border_px, "a number >= 0 px",
                              [](double px) { return px >= 0.0; });
      placement->VisitChecked("tilt_deg", &s->max_tilt_deg, "a number in [0, 90) deg",
                              [](double deg) { return deg >= 0.0 && deg < 90.0; });
    });
    in->VisitSection("hand_eye_error", [s](auto* error) {
      error->VisitChecked("translation", &s->hand_eye_error_translation, "a number >= 0 m",
                          [](double m) { return m >= 0.0 && std::isfinite(m); });
      error->VisitChecked("rotation_deg", &s->hand_eye_error_rotation_deg,
                          "a number in [0, 180] deg",
                          [](double deg) { return deg >= 0.0 && deg <= 180.0; });
    });
    in->VisitSection("target", [s](auto* target) {
      RandomTargetOptions& o = s->target;
      target->Visit("random", &s->random_target);
      target->VisitRange("features", &o.min_features, &o.max_features,
                         "[min, max] feature counts");
      target->VisitRange("extent", &o.min_extent, &o.max_extent);
      target->Visit("max_height", &o.max_height);
      target->Visit("min_depth", &o.min_depth);
      target->VisitChecked("desired_fill", &s->desired_fill, "a share in (0, 1]",
                           [](double share) { return share > 0.0 && share <= 1.0; });
    });
  });
}

ClosedLoopScenario LoadClosedLoopScenario(const std::string& path) {
  return LoadClosedLoopScenario(YamlReader::FromFile(path));
}

ClosedLoopScenario LoadClosedLoopScenario(const YamlReader& reader) {
  const std::vector<std::string> file_keys = {"kind",      "robot_sim", "camera_sim",
                                              "tracker",   "estimator", "controller"};
  // Unknown keys first, before the files they might misname are opened.
  reader.RejectUnknownKeys(YamlFieldKeys<ClosedLoopScenario>(file_keys));
  const std::string kind = reader.GetString("kind");
  if (kind != "closed_loop") reader.Fail("kind", "'closed_loop'", "'" + kind + "'");
  ClosedLoopScenario scenario;
  scenario.file = reader.file();
  ClosedLoopSetup& setup = scenario.setup;
  setup.robot_sim = LoadRobotSimConfig(reader.GetPath("robot_sim"));
  const CameraSimConfig camera_sim = LoadCameraSimConfig(reader.GetPath("camera_sim"));
  setup.estimator = LoadEstimatorNodeConfig(reader.GetPath("estimator"));
  setup.controller = LoadControllerConfig(reader.GetPath("controller"));
  setup.camera = camera_sim.camera;
  setup.target = camera_sim.scene.target;
  setup.X_BO = camera_sim.scene.X_BO;
  setup.frame_rate = camera_sim.frame_rate;
  setup.duration = 60.0;
  setup.feature_camera.pixel_noise_std = camera_sim.camera.pixel_noise_std;
  // The placement border defaults to the controller's planned image margin, the room the dot
  // tracker needs; a placement or target section asks for random draws unless it says
  // random: false.
  scenario.placement_border_px = setup.controller.controller.target_excitation.image_margin_px;
  const YamlReader in = reader.Has("in_process") ? reader.Child("in_process") : reader;
  const bool has_in_process = reader.Has("in_process");
  scenario.random_placement = has_in_process && in.Has("placement");
  scenario.random_target = has_in_process && in.Has("target");
  ReadYamlFields(reader, &scenario, file_keys);
  if (has_in_process && in.Has("placement") && !(scenario.min_yaw_deg <= scenario.max_yaw_deg)) {
    in.Child("placement")
        .Fail("yaw_deg", "[lo, hi] with lo <= hi",
              "[" + FormatYamlNumber(scenario.min_yaw_deg) + ", " +
                  FormatYamlNumber(scenario.max_yaw_deg) + "]");
  }
  if (has_in_process && in.Has("target")) {
    in.Child("target").Check("", "valid random-target options",
                             [&] { scenario.target.Validate(); });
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
  // The hand-eye error has a stream of its own too: the same trial draws the same scene with
  // and without it.
  if (scenario.hand_eye_error_translation > 0.0 || scenario.hand_eye_error_rotation_deg > 0.0) {
    std::seed_seq error_seed{setup.seed, uint64_t{0x4a0de}};
    std::mt19937_64 error_rng(error_seed);
    const Vector3 p = scenario.hand_eye_error_translation * RandomDirection(&error_rng);
    const Matrix3 R =
        Eigen::AngleAxisd(kRadiansPerDegree * scenario.hand_eye_error_rotation_deg,
                          RandomDirection(&error_rng))
            .toRotationMatrix();
    // The error in C: X_EC_told = X_EC_true * X_CC', the told camera C' off the true C.
    const Pose X_EC_told = setup.camera.X_EC * MakePose(R, p);
    setup.estimator.camera.X_EC = X_EC_told;
    setup.controller.camera.X_EC = X_EC_told;
  }
  double tilt = 0.0;
  Vector3 tilt_axis = Vector3::UnitX();
  if (scenario.max_tilt_deg > 0.0) {
    std::seed_seq tilt_seed{setup.seed, uint64_t{0x7117}};
    std::mt19937_64 tilt_rng(tilt_seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    tilt = kRadiansPerDegree * scenario.max_tilt_deg * unit(tilt_rng);
    const double azimuth = 2.0 * M_PI * unit(tilt_rng);
    tilt_axis = Vector3(std::cos(azimuth), std::sin(azimuth), 0.0);
  }
  const Matrix3 R_tilt = Eigen::AngleAxisd(tilt, tilt_axis).toRotationMatrix();
  if (!scenario.random_placement && tilt > 0.0) {
    setup.X_BO.linear() = R_tilt * setup.X_BO.linear();
  }
  if (scenario.random_placement) {
    const SerialArm arm(setup.robot_sim.options.robot.arm);
    const Pose X_BE_home = arm.ForwardKinematics(setup.robot_sim.options.StartPosition());
    const Pose X_BC_home = X_BE_home * setup.camera.X_EC;
    const double z = setup.X_BO.translation().z();
    const Eigen::Vector4d box = ViewFootprint(setup.camera.intrinsics, X_BC_home, z);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double min_yaw = kRadiansPerDegree * scenario.min_yaw_deg;
    const double max_yaw = kRadiansPerDegree * scenario.max_yaw_deg;
    bool placed = false;
    for (int draw = 0; draw < kMaxPlacementDraws && !placed; ++draw) {
      const double yaw = min_yaw + (max_yaw - min_yaw) * unit(rng);
      const Vector3 p_BO(box[0] + (box[1] - box[0]) * unit(rng),
                         box[2] + (box[3] - box[2]) * unit(rng), z);
      const Pose X_BO = MakePose(R_tilt * RotationFromRpy(Vector3(yaw, 0.0, 0.0)), p_BO);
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
