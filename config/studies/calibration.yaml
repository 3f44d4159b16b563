# The closed loop with a real calibration (docs/RESULTS.md, "A loop that survives a real
# calibration"): the whole loop of sim/launch.sh in process, on random placements of the
# paper's target at any yaw, with the estimator and the controller told an X_EC off the true
# one (the camera that renders) in a random direction per run, with the target tilted, and at
# a real tracker's pixel noise.
#   pbvs_experiment --study calibration --out results/calibration
# Each variant draws the same placements (seeds 1..N): only what it names differs.
name: calibration
description: "The closed loop in process with X_EC off by 2 mm / 0.4 deg, 5 mm / 2 deg and 10 mm / 5 deg, tilted targets, and 0.25 / 0.5 px pixel noise."
base: ../scenarios/closed_loop.yaml
overrides:
  duration: 40.0
  in_process: {pixel_noise_std: 0.05, placement: {random: true, yaw_deg: [-180, 180]}}
variants:
  - name: as_before
    description: "X_EC as rendered, 100 placements, with the estimator and controller as they were before (config/estimator_node_fixed_hand_eye.yaml, config/controller_plain_cone.yaml): no online X_EC, no still-arm integration, the plain cone, no release."
    overrides:
      estimator: ../estimator_node_fixed_hand_eye.yaml
      controller: ../controller_plain_cone.yaml
      in_process: {trials: 100}
  - name: as_before_0.5px
    description: "As before, at 0.5 px pixel noise, 100 placements."
    overrides:
      estimator: ../estimator_node_fixed_hand_eye.yaml
      controller: ../controller_plain_cone.yaml
      in_process: {trials: 100, pixel_noise_std: 0.5}
  - name: as_before_X_EC_2mm
    description: "As before, with X_EC told 2 mm and 0.4 deg off, 100 placements."
    overrides:
      estimator: ../estimator_node_fixed_hand_eye.yaml
      controller: ../controller_plain_cone.yaml
      in_process: {trials: 100, hand_eye_error: {translation: 0.002, rotation_deg: 0.4}}
  - name: true_X_EC
    description: "X_EC as rendered, 100 placements (the reference of the other variants)."
    overrides: {in_process: {trials: 100}}
  - name: X_EC_2mm
    description: "X_EC told 2 mm and 0.4 deg off, 100 placements."
    overrides: {in_process: {trials: 100, hand_eye_error: {translation: 0.002, rotation_deg: 0.4}}}
  - name: X_EC_5mm
    description: "X_EC told 5 mm and 2 deg off, 100 placements."
    overrides: {in_process: {trials: 100, hand_eye_error: {translation: 0.005, rotation_deg: 2.0}}}
  - name: X_EC_10mm
    description: "X_EC told 10 mm and 5 deg off, 100 placements."
    overrides: {in_process: {trials: 100, hand_eye_error: {translation: 0.010, rotation_deg: 5.0}}}
  - name: tilted_10deg
    description: "The target tilted up to 10 deg about a random horizontal axis, 200 placements."
    overrides: {in_process: {trials: 200, placement: {tilt_deg: 10.0}}}
  - name: noise_0.25px
    description: "0.25 px pixel noise, 100 placements."
    overrides: {in_process: {trials: 100, pixel_noise_std: 0.25}}
  - name: noise_0.5px
    description: "0.5 px pixel noise (the estimator's assumption), 100 placements."
    overrides: {in_process: {trials: 100, pixel_noise_std: 0.5}}
