# The estimator beyond the paper's scene (docs/RESULTS.md, "Beyond the paper's scene"): the
# decoupled EKF from the rough start on 200 random scenes per variant, against the bundle
# adjustment over every image of the same scene (and over the first 5 s), and the
# ideal-model pose EKF (scenarios/random_scenes.yaml says what is drawn). Every estimator is
# told the scenes' pixel noise. Variants: the shipped config/estimator.yaml at 0.25, 0.5 and
# 1 px, noise-free (the encoders still quantised and read off the exposures' grid), on
# exact data (exact encoders read at the exposure) and with every feature hidden for 5 s
# (the loss test); without its window
# (estimator_all_images.yaml) and as it shipped before (estimator_paper_pairs.yaml) at
# 0.5 px. About 30-60 s per variant here.
#   pbvs_experiment --study random_scenes --out results/random_scenes
name: random_scenes
description: "The shipped decoupled EKF on random targets, placements, motions, cameras, ROBOT_STATUS rates and encoders, at 0.25, 0.5 and 1 px and noise-free, against its window-less and its former self."
base: ../scenarios/random_scenes.yaml
trials: 200
variants:
  - {name: shipped_0.25px, description: "config/estimator.yaml, 0.25 px.", overrides: {noise: {pixel_std: 0.25}}}
  - {name: shipped_0.5px, description: "config/estimator.yaml, 0.5 px.", overrides: {noise: {pixel_std: 0.5}}}
  - {name: shipped_1px, description: "config/estimator.yaml, 1 px.", overrides: {noise: {pixel_std: 1.0}}}
  - {name: shipped_noise_free, description: "config/estimator.yaml, exact pixels.", overrides: {noise: {pixel_std: 0.0}}}
  - name: shipped_exact
    description: "config/estimator.yaml, exact pixels and exact encoders read at the exposure."
    overrides:
      noise: {pixel_std: 0.0}
      dekf: {scene_distribution: {encoder_bits: [0, 0], status_rate_hz: [1.0e7, 1.0e7]}}
  - name: shipped_loss_0.5px
    description: "config/estimator.yaml, 0.5 px, every feature hidden from 30 s to 35 s (u = v = NaN, not found): the model is judged 3 s after the return (the first pairs across the gap are then in) against its error before the loss."
    overrides: {noise: {pixel_std: 0.5}, dekf: {loss: {at: 30.0, duration: 5.0, judge_after: 3.0}}}
  - name: all_images_0.5px
    description: "config/estimator_all_images.yaml (no relinearisation window), 0.5 px."
    overrides: {estimator: ../estimator_all_images.yaml, noise: {pixel_std: 0.5}}
  - name: paper_pairs_0.5px
    description: "config/estimator_paper_pairs.yaml (as shipped before), 0.5 px."
    overrides: {estimator: ../estimator_paper_pairs.yaml, noise: {pixel_std: 0.5}}
