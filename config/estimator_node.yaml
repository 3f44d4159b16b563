# The estimator process (pbvs_estimator, lib/estimator_node/): which camera, robot, target and
# estimator configs it uses (paths relative to this file) and how it handles the bus.
# Units: s, Hz, px as the keys say.

bus: bus.yaml                # the bus contract: time window, authentication, limits
camera: camera.yaml        # intrinsics and hand-eye calibration X_EC
robot: robot.yaml          # DH table: X_BE(q) by forward kinematics
target: target.yaml        # labels in model order, the frame features, dot diameters
estimator: estimator.yaml  # the shipped decoupled EKF (every view in one pair, re-linearised)
# The closed loop excites until the model has converged by its covariance (and its
# innovations fit the pixel noise), so the estimator that uses every image ends the
# excitation soonest: each view enters exactly one pair, 60 frames apart, from frame 60 on
# (estimator_node_paper_pairs.yaml: one pair every 60 frames, the loop as it first landed).

# Pairing each image with the arm: ROBOT_STATUS positions are interpolated linearly at the
# image's exposure time (IMAGE_FEATURES.utime).
joint_history_s: 2.0       # s of ROBOT_STATUS kept
max_wait_s: 0.05           # s a frame waits for a ROBOT_STATUS newer than its exposure
max_extrapolation_s: 0.02  # s beyond the newest ROBOT_STATUS the joints may then be
                           # extrapolated; a frame further out is dropped and counted
max_buffered_frames: 10    # frames waiting at once; more drop the oldest

# Loss: with fewer than pose_ekf.min_features features the pose EKF only predicts (status
# LOST after lost_timeout, estimator.yaml). When the features come back the pose is
# re-acquired with the kept model (PnP, checked against the pixel noise and the model's
# covariance). Only if, after this long without a pose update, the features seen cannot be
# explained by the kept model does the estimator start again from the rough estimate.
# 0 never restarts.
reinit_after_lost_s: 2.0

nominal_frame_rate_hz: 30.0      # Hz, prediction horizon until the frame interval is measured
model_republish_interval_s: 1.0  # s, TARGET_MODEL also repeated this often (0: changes only)
publish_predictions: true        # FEATURE_PREDICTION for the tracker
# With pose_ekf.ego_motion the prediction moves the pose by the arm's own motion over the
# horizon: the joint velocity from a quadratic fit to this much ROBOT_STATUS (>= 3 samples,
# else constant velocity).
joint_velocity_window_s: 0.05    # s

# FEATURE_PREDICTION windows: half size = sigma_multiplier * std of the predicted innovation
# + the dot's projected radius + margin_px, clamped to [min_half_size_px, max_half_size_px].
prediction:
  sigma_multiplier: 3.0
  margin_px: 2.0
  min_half_size_px: 6.0
  max_half_size_px: 60.0
  include_model_covariance: true   # the model EKF's point covariance widens the windows

# The hand-eye pose X_EC refined online from the target the loop servos to
# (docs/decoupled_ekf.md, "Hand-eye refined online"): the views the loop makes anyway, with
# the encoders' X_BE, adjusted together (model, target pose, X_EC); once every axis of X_EC's
# std is within the trusted_* figures and the residuals fit the pixel noise, the estimator
# restarts with it and TARGET_MODEL carries it (hand_eye_state REFINED).
hand_eye:
  enabled: true
  view_interval_s: 0.03          # s of image time between the views kept (every 30 Hz frame)
  min_view_translation: 0.001    # m: a view is kept only once the flange moved this much
  min_view_rotation: 0.0035      # rad (0.2 deg) or turned this much since the last kept one
  max_views: 300                 # when full, every second view goes and the interval doubles
  min_views: 30
  refine_interval_s: 1.0         # s of image time between adjustments
  max_iterations: 30
  prior_translation_std: 0.02    # m per axis: camera.yaml's X_EC is taken to be within this
  prior_rotation_std: 0.17       # rad per axis (~10 deg)
  # An X_EC error enters X_EO = X_EC X_CO, and so the final error, one to one: trusted at half
  # the finish's accuracy (0.1 mm, 0.03 deg), the other half left to the pose estimate.
  trusted_translation_std: 5.0e-5  # m, every axis of C
  trusted_rotation_std: 2.6e-4     # rad (0.015 deg), every axis
  max_rms_ratio: 1.5             # residual RMS at most this times pose_ekf.pixel_std
