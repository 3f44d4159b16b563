# Every view in exactly one model-update pair (config/estimator_all_images.yaml) with the
# pairs re-linearised: the model EKF re-solves its window of pairs at every update
# (relinearisation_window, lib/estimation/model_ekf.h) and treats the rough start as a guess,
# not as information, once the pairs outweigh it. Each view enters one pair, so R_k is the
# propagated pixel noise as it is (measurement_noise_scale 1: no factor). Over 200 random
# scenes (docs/RESULTS.md, "Beyond the paper's scene") its median final model error is
# 1.0-1.2x the bundle adjustment over every image, and exact data end exact.
extends: estimator_all_images.yaml

model_ekf:
  measurement_noise_scale: 1.0
  relinearisation_window: 30   # pairs re-solved together (cost per update ~ 30 pairs)
  # R_k at the estimate's prediction of each pair's points, not at its own noisy midpoints
  # (whose error would set its weight: a bias that never averages out).
  noise_at_estimate: true
