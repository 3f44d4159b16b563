# The closed-loop placement study of docs/RESULTS.md: the whole loop of sim/launch.sh in
# process (the same robot sim, estimator and controller configs; the camera and the tracker
# replaced by the true features projected with noise, each seen only when its whole dot is in
# the image and clear of the others), on random placements of the target anywhere the home
# view shows it whole, at any yaw, for the paper's target and random targets of 4 to 8
# features, on the 5-joint arm and the 6-joint one, and over pixel noise.
#   pbvs_experiment --study placements --out results/placements
# 0.05 px is at or above what this project's trackers measure on the rendered images (dots
# 0.013 px RMS, AprilTag 0.048 px RMS: README, "Sensors and tracker"); the noise variants
# show how the figures scale beyond it. The estimator assumes 0.5 px throughout (its config).
name: placements
description: "The closed loop in process on random placements and targets, two arms, four noise levels."
base: ../scenarios/closed_loop.yaml
overrides:
  duration: 30.0
  in_process: {pixel_noise_std: 0.05, placement: {random: true, yaw_deg: [-180, 180]}}
variants:
  - name: paper_target
    description: "The paper's target, 200 random placements, the CRS-style 5-DOF arm."
    overrides: {in_process: {trials: 200}}
  - name: random_targets
    description: "200 random targets of 4 to 8 features, random placements, the 5-DOF arm."
    overrides: {in_process: {trials: 200, target: {random: true, features: [4, 8]}}}
  - name: ur5e_paper_target
    description: "The paper's target, 100 random placements, the UR5e-like 6-DOF arm."
    overrides:
      robot_sim: ../robot_sim_ur5e.yaml
      camera_sim: ../camera_sim_ur5e.yaml
      estimator: ../estimator_node_ur5e.yaml
      controller: ../controller_ur5e.yaml
      in_process: {trials: 100}
  - name: ur5e_random_targets
    description: "50 random targets, random placements, the 6-DOF arm."
    overrides:
      robot_sim: ../robot_sim_ur5e.yaml
      camera_sim: ../camera_sim_ur5e.yaml
      estimator: ../estimator_node_ur5e.yaml
      controller: ../controller_ur5e.yaml
      in_process: {trials: 50, target: {random: true, features: [4, 8]}}
  - name: noise_0.1px
    description: "The paper's target, 100 random placements, 0.1 px pixel noise."
    overrides: {in_process: {trials: 100, pixel_noise_std: 0.1}}
  - name: noise_0.25px
    description: "The paper's target, 100 random placements, 0.25 px pixel noise."
    overrides: {in_process: {trials: 100, pixel_noise_std: 0.25}}
  - name: noise_0.5px
    description: "The paper's target, 100 random placements, 0.5 px pixel noise (the estimator's assumption)."
    overrides: {in_process: {trials: 100, pixel_noise_std: 0.5}}
  - name: paper_excitation
    description: "The paper's target, 200 random placements, with the controller as it landed before (config/controller_paper_excitation.yaml) and the paper-pair estimator (config/estimator_paper_pairs.yaml)."
    overrides:
      controller: ../controller_paper_excitation.yaml
      estimator: ../estimator_node_paper_pairs.yaml
      duration: 60.0
      in_process: {trials: 200}
