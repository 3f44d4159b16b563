# The paper's one model-update pair every N frames, with the target pose X_BO in the model
# EKF's state (not in the paper) and R_k doubled: config/estimator.yaml as it shipped before
# the random-scene study (docs/RESULTS.md, "Beyond the paper's scene"), kept because the
# paper-scene tables and studies were measured with it. The paper's exact filter is
# estimator_paper.yaml; the shipped one is estimator.yaml.
# The decoupled EKF (paper section IV) and its initialisation (sections II, III).
# Every key is optional; units are SI (m, rad, s) unless the key says _deg or _px.

initialization: rough          # rough (single view, section III) | midpoint (two views)
target_plane_height: 0.0       # m, z_B of the plane the rough method assumes the dots lie in
model_update_interval: 60      # N: model EKF every N pose-EKF samples (paper: 60 at 30 Hz)
# Which view pairs update the model: paper = (k-N, k) for k = N, 2N, ... (the paper);
# every_frame = (k-N, k) for every k >= N (each view in two pairs); disjoint = (k-N, k) when
# floor(k/N) is odd (each view in exactly one pair). See docs/decoupled_ekf.md.
model_update_pairs: paper
overlapping_pairs_noise_scale: 2.0  # every_frame: R_k times this (each view is used twice)
retry_skipped_updates: true     # paper pairs: retry a skipped update on the next frames
min_parallax_deg: 2.0          # view pairs whose smallest ray angle is below this are skipped
init_min_parallax_deg: 5.0     # midpoint initialisation waits for two views this far apart
rough_initial_model_std: 0.02  # m, model EKF prior std per coordinate after a rough start
midpoint_initial_model_std: 0.003  # m, after a midpoint start
model_converged_std: 0.0005    # m, the model is converged when every coordinate std is below
lost_timeout: 0.5              # s without a pose update before the status is LOST
midpoint_after_rough: false    # after a rough start, switch to the midpoint model once two
                               # views are init_min_parallax_deg apart (section II)

rough:
  roll_step_deg: 1.0           # the exhaustive roll search over [-180, 179] deg
  refine_roll: true            # golden-section refinement around the best step

pose_ekf:
  pixel_std: 0.5               # px, measurement noise R = pixel_std^2 I
  linear_acceleration_psd: 0.05    # (m/s^2)^2/Hz, white-acceleration process noise
  angular_acceleration_psd: 0.5    # (rad/s^2)^2/Hz
  initial_position_std: 0.03   # m
  initial_angle_std: 0.7       # rad (the rough start can be off by tens of degrees)
  initial_linear_rate_std: 0.05    # m/s
  initial_angular_rate_std: 0.3    # rad/s
  min_features: 3              # fewer features: predict only
  # Per-feature innovation gate: chi2(2 dof, 0.999) = 13.8; 0 disables it. Used once the
  # model EKF has updated the initial model, widened by the model's own uncertainty, and
  # overridden when it would reject most features (the prediction is wrong, not they).
  gate_chi2: 13.8
  # Predict the relative pose by the end-effector motion the encoders measured between
  # frames (not in the paper, which uses the constant-velocity model alone).
  ego_motion: false

model_ekf:
  # Multiplies R_k propagated from the pixel noise. 2: the paper's pairs (k-N, k), (k, k+N)
  # share view k, so each view's information enters two updates (docs/decoupled_ekf.md);
  # with 1 the filter's covariance is half what its errors are (NEES 2x its dof).
  measurement_noise_scale: 2.0
  frame_noise: true            # R_k includes the noise of the frame of eq. (8) (see docs)
  # Estimate the target pose X_BO alongside the model, measuring the triangulated points in
  # the base B (not in the paper, whose eq. (15) rebuilds the eq. (8) frame from every pair:
  # config/estimator_paper.yaml). With one frame refined by every pair, the model EKF
  # matches the batch bundle adjustment on the same views (docs/RESULTS.md).
  estimate_target_pose: true
  initial_target_position_std: 0.05  # m, prior std of X_BO around the start's X_BE * X_EO
  initial_target_angle_std: 0.5      # rad
