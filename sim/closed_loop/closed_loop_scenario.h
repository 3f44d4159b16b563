#pragma once
// A closed-loop scenario (config/scenarios/closed_loop.yaml, kind closed_loop) as the
// in-process simulation runs it: the configs sim/launch.sh hands its processes (robot_sim,
// camera_sim, estimator, controller; the tracker is replaced by FeatureCamera) and the
// scenario's optional `in_process` section:
//   trials, seed            Monte Carlo trials, trial i with seed + i
//   duration                s of each run (default: the scenario's duration)
//   X_BO                    the target's pose (default: camera_sim.yaml's)
//   pixel_noise_std         px (default: camera.yaml's pixel_noise_std)
//   feature_latency         s from exposure to IMAGE_FEATURES (default 0.03, as measured
//                           on the processes)
//   border_px, min_gap_px   FeatureCamera's visibility rule
//   placement: {random: true, yaw_deg: [lo, hi], border_px: 20}
//       each trial puts the target at a random x, y in the region of the table the home view
//       covers and a random yaw, keeping only placements whose every dot the home view shows
//       border_px inside the image (default: the controller's planned image margin, the
//       room the dot tracker needs: a dot 2 px from the edge it does not find); else
//       camera_sim.yaml's X_BO
//   target: {random: true, features: [lo, hi], extent: [lo, hi], max_height, min_depth,
//            desired_fill}
//       each trial draws a target (experiment/random_scene.h) and its desired pose (the
//       camera above it, the target filling desired_fill of the image); else the target
//       and the controller's desired pose of the configs
//   placement: {tilt_deg: t}  tilts each trial's target by an angle drawn uniformly in
//       [0, t] about a random horizontal axis through its origin (a real object rarely
//       lies flat; a 5-joint arm cannot follow every tilt: control/reachability.h)
//   hand_eye_error: {translation: m, rotation_deg: deg}
//       the estimator and the controller are told an X_EC off the true one (the camera's,
//       which renders) by this much, in a random direction per trial (translation and
//       rotation axis drawn uniformly on the sphere): a real calibration's error

#include <cstdint>
#include <string>

#include "sim/closed_loop/closed_loop_sim.h"
#include "config/yaml_reader.h"
#include "experiment/random_scene.h"

namespace pbvs {

struct ClosedLoopScenario {
  std::string name;
  std::string description;
  std::string file;
  ClosedLoopSetup setup;  // the configs' world: its target, X_BO and desired pose
  int trials = 1;
  uint64_t seed = 1;
  bool random_placement = false;
  double min_yaw_deg = -180.0;  // deg
  double max_yaw_deg = 180.0;   // deg
  double placement_border_px = 20.0;  // px, every dot this far inside the home view
  bool random_target = false;
  RandomTargetOptions target;
  double desired_fill = 0.5;  // share of the image the random target spans at the goal
  double max_tilt_deg = 0.0;  // deg, [0, 90), the random placement's largest tilt
  double hand_eye_error_translation = 0.0;   // m, >= 0, |p| of the X_EC error told
  double hand_eye_error_rotation_deg = 0.0;  // deg, >= 0, its angle
};

// Throws ConfigError naming the file, key, what was expected and what was received.
ClosedLoopScenario LoadClosedLoopScenario(const std::string& path);
ClosedLoopScenario LoadClosedLoopScenario(const YamlReader& reader);

// The setup of trial i (seed = scenario.seed + i): the random target and placement drawn
// from that seed where the scenario asks for them. Throws std::runtime_error if no
// placement with the whole target in the home view is found in 1000 draws.
ClosedLoopSetup TrialSetup(const ClosedLoopScenario& scenario, int trial);

}  // namespace pbvs
