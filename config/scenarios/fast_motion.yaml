# Like paper_dekf (section V.B), but the camera runs the ellipse 3.3x faster (period 1.2 s,
# up to 0.3 m/s): a test of the pose EKF's prediction. fast_motion uses the paper's
# constant-velocity model, fast_motion_ego the ego-motion-aided prediction
# (pose_ekf.ego_motion, config/estimator_ego_motion.yaml). Same seeds, same noise.
name: fast_motion
description: "Fast periodic motion (period 1.2 s, 3.3x faster than paper_dekf) with the paper's constant-velocity prediction."
kind: dekf
camera: ../camera.yaml
robot: ../robot.yaml
target: ../target.yaml
estimator: ../estimator_paper_pairs.yaml
world:
  X_BO: {translation: [0.35, -0.07, 0.015], rpy_deg: [20.0, 0.0, 0.0]}
noise:
  pixel_std: 0.5             # px
  encoder_resolution: 1.0e-4 # rad
trials: 100
seed: 1
dekf:
  duration: 60.0             # s
  camera_rate: 30.0          # Hz
  motion:
    # The camera centre runs on an ellipse in the plane z_B = 0.27 m, looking straight down.
    center: [0.379, -0.047, 0.27]   # m
    radii: [0.05, 0.03]             # m, along x_B and y_B
    period: 1.2                     # s; N = 60 frames is 1.67 periods: views 240 deg apart
    yaw_deg: 0.0                    # camera yaw about the vertical, looking straight down
  evaluation:
    converge_rms: 0.001      # m: converged once the model RMS stays below 1 mm...
    converge_within: 20.0    # s: ...from no later than 20 s
    final_rms: 0.0005        # m: and is below 0.5 mm at the end
    pose_error_after: 20.0   # s: pose errors averaged over [20 s, end]
