# The estimator beyond the paper's scene (docs/RESULTS.md, "Beyond the paper's scene"): the
# shipped decoupled EKF from the rough start on 200 random scenes per pixel noise level,
# against the bundle adjustment over every image of the same scene and the ideal-model pose
# EKF (scenarios/random_scenes.yaml says what is drawn). About 30-60 s per variant.
#   pbvs_experiment --study random_scenes --out results/random_scenes
name: random_scenes
description: "The shipped decoupled EKF on random targets, placements, motions, cameras, ROBOT_STATUS rates and encoders, at 0.25, 0.5 and 1 px and noise-free."
base: ../scenarios/random_scenes.yaml
trials: 200
variants:
  - name: noise_0.5px
    description: "0.5 px pixel noise."
    overrides: {noise: {pixel_std: 0.5}}
  - name: noise_1px
    description: "1 px pixel noise."
    overrides: {noise: {pixel_std: 1.0}}
  - name: noise_0.25px
    description: "0.25 px pixel noise."
    overrides: {noise: {pixel_std: 0.25}}
  - name: noise_free
    description: "Exact pixels; the encoders still quantised and read off the exposures' grid."
    overrides: {noise: {pixel_std: 0.0}}
