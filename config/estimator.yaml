# The shipped decoupled EKF: the paper's filter (section IV) made to hold beyond the paper's
# scene (docs/RESULTS.md, "Beyond the paper's scene", 200 random targets, placements,
# motions, cameras and encoders per noise level). Not in the paper: the target pose X_BO in
# the model EKF's state, every view in exactly one model-update pair, the pairs re-solved in
# a window around the newest estimate (relinearisation), R_k evaluated at the estimate, and
# a NIS monitor that withholds `converged` while the innovations do not fit pixel_std. No
# factor is fitted to a scene: R_k is the propagated pixel noise as it is.
# estimator_paper.yaml is the paper's filter exactly; estimator_paper_pairs.yaml the one
# this file was before; estimator_all_images.yaml this one without the window.
# The decoupled EKF (paper section IV) and its initialisation (sections II, III).
# Every key is optional; units are SI (m, rad, s) unless the key says _deg or _px.

initialization: rough          # rough (single view, section III) | midpoint (two views)
target_plane_height: 0.0       # m, z_B of the plane the rough method assumes the dots lie in
model_update_interval: 60      # N: model EKF every N pose-EKF samples (paper: 60 at 30 Hz)
# Which view pairs update the model: paper = (k-N, k) for k = N, 2N, ... (the paper);
# every_frame = (k-N, k) for every k >= N (each view in two pairs); disjoint = (k-N, k) when
# floor(k/N) is odd (each view in exactly one pair). See docs/decoupled_ekf.md.
model_update_pairs: disjoint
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
  # The still arm (docs/decoupled_ekf.md, "A precise finish"): while the flange moved less
  # than this between two frames by the encoders (at 30 Hz: 3 mm/s and 0.86 deg/s, a few
  # encoder steps of 1e-4 rad at the arm's 0.3-0.5 m levers), the pose is moved by that
  # measured motion with the rates held at zero and no process noise, so it integrates every
  # frame of the still phase. 0 for either turns it off.
  still_translation: 1.0e-4    # m per frame
  still_rotation: 5.0e-4       # rad per frame

model_ekf:
  # Multiplies R_k propagated from the pixel noise: 1, no factor. Disjoint pairs are
  # independent, and R_k is evaluated at the estimate (noise_at_estimate below), so the
  # propagated pixel noise is the pair's covariance as it is (docs/decoupled_ekf.md).
  measurement_noise_scale: 1.0
  frame_noise: true            # R_k includes the noise of the frame of eq. (8) (see docs)
  # Estimate the target pose X_BO alongside the model, measuring the triangulated points in
  # the base B (not in the paper; every pair then refines one frame instead of its own).
  estimate_target_pose: true
  initial_target_position_std: 0.05  # m, prior std of X_BO around the start's X_BE * X_EO
  initial_target_angle_std: 0.5      # rad
  # R_k at the estimate's prediction of each pair's points, not at its own noisy midpoints
  # (whose error would then set its weight: a bias that does not average out).
  noise_at_estimate: true
  # Pairs re-solved together at every update (Gauss-Newton on their MAP around the newest
  # estimate), then folded into the prior: the first linearisation, made around the rough
  # start, is never kept (cost per update ~ 30 pairs; lib/estimation/core/model_ekf.h).
  relinearisation_window: 30

# The model updates' innovations against pixel_std: over the last `window` updates, NIS
# above chi-square's 1 - false_alarm quantile withholds `converged` and says why (log and
# PBVS_HEALTH), naming the pixel noise the innovations fit (lib/estimation/core/nis_monitor.h).
nis_monitor:
  window: 30                   # model updates (1 s of pairs at 30 Hz); 0: off
  false_alarm: 0.001           # per side
