# The accuracy study of docs/RESULTS.md: every estimator on the same simulated frames of the
# paper's section V.B motion, over pixel noise, starts, motion amplitude and speed, and the
# number of features, 100 trials per variant (seeds 1..100).
#   pbvs_experiment --study accuracy --out results/accuracy
name: accuracy
description: "Decoupled EKF (ours and the paper's), augmented-state EKF, dual EKF, ideal-model pose EKF and batch bundle adjustment on the section V.B motion."
base: ../scenarios/paper_dekf.yaml
trials: 100
overrides:
  dekf:
    bundle_adjustment: {consumed_views: true, all_images: true}
    estimators:
      # The shipped decoupled EKF (the primary: the bound and the bundle adjustment use its
      # views): every view in one pair, re-linearised, the target pose X_BO in the state.
      - {name: dekf, method: dekf, estimator: ../estimator.yaml}
      # As shipped before the random-scene study: one pair every N = 60 frames, R_k doubled.
      - {name: dekf_paper_pairs, method: dekf, estimator: ../estimator_paper_pairs.yaml}
      # The paper's exactly: each pair's points in their own eq. (8) frame.
      - {name: dekf_paper, method: dekf, estimator: ../estimator_paper.yaml}
      # The shipped one without relinearisation (each pair linearised once).
      - {name: dekf_all_images, method: dekf, estimator: ../estimator_all_images.yaml}
      # More images with the paper's measurement: every frame's pair (k-N, k), R_k doubled.
      - {name: dekf_every_frame, method: dekf, estimator: ../estimator_every_frame.yaml}
      - {name: augmented, method: augmented, estimator: ../estimator_paper_pairs.yaml}
      # The baselines with the encoders' motion in their prediction (not in the paper) and
      # the near-zero process noise that lets it pin the model's scale.
      - {name: augmented_ego, method: augmented, estimator: ../estimator_ego_motion_tight.yaml}
      - {name: dual, method: dual, estimator: ../estimator_paper_pairs.yaml}
      - {name: dual_ego, method: dual, estimator: ../estimator_ego_motion_tight.yaml}
      - {name: ideal_model, method: ideal_model, estimator: ../estimator_paper_pairs.yaml}
variants:
  - name: baseline
    description: "0.5 px, rough start (the paper's section V.B)."
  - name: noise_0.25px
    description: "0.25 px pixel noise."
    overrides: {noise: {pixel_std: 0.25}}
  - name: noise_1px
    description: "1 px pixel noise."
    overrides: {noise: {pixel_std: 1.0}}
  - name: start_midpoint
    description: "Midpoint start (section II) on the first two views 5 degrees apart."
    overrides: {dekf: {start: {method: midpoint}}}
  - name: start_perturbed
    description: "Start at the truth with 5 mm per model coordinate, 1 cm per axis and 5 degrees per angle of error."
    overrides: {dekf: {start: {method: perturbed_truth, model_std: 0.005, position_std: 0.01, angle_std_deg: 5}}}
  - name: start_perturbed_large
    description: "Start at the truth with 15 mm, 3 cm and 15 degrees of error."
    overrides: {dekf: {start: {method: perturbed_truth, model_std: 0.015, position_std: 0.03, angle_std_deg: 15}}}
  - name: amplitude_half
    description: "Half the motion amplitude (ellipse radii 2.5 x 1.5 cm)."
    overrides: {dekf: {motion: {radii: [0.025, 0.015]}}}
  - name: amplitude_1.5x
    description: "1.5 times the motion amplitude (7.5 x 4.5 cm)."
    overrides: {dekf: {motion: {radii: [0.075, 0.045]}}}
  - name: period_8s
    description: "Half the speed: an 8 s period, so the N = 60 pairs are a quarter period apart."
    overrides: {dekf: {motion: {period: 8.0}}}
  - name: period_2.4s
    description: "1.7 times the speed: a 2.4 s period, so the N = 60 pairs are 300 degrees apart."
    overrides: {dekf: {motion: {period: 2.4}}}
  - name: p3
    description: "p = 3 features (only the frame's three)."
    overrides: {target: ../target_p3.yaml}
  - name: p4
    description: "p = 4 features."
    overrides: {target: ../target_p4.yaml}
  - name: p6
    description: "p = 6 features."
    overrides: {target: ../target_p6.yaml}
