# The paper's section V.B: the decoupled EKF from the rough start while the end-effector
# moves periodically in a plane parallel to the base; pose EKF at 30 Hz, model EKF every
# 60 samples (config/estimator_paper_pairs.yaml), and a pose EKF given the true model alongside.
name: paper_dekf
description: "Section V.B: decoupled EKF from the rough start under periodic motion, with the ideal-model pose EKF alongside."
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
    period: 4.0                     # s; N = 60 frames is half a period: opposite views
    yaw_deg: 0.0                    # camera yaw about the vertical, looking straight down
  evaluation:
    converge_rms: 0.001      # m: converged once the model RMS stays below 1 mm...
    converge_within: 20.0    # s: ...from no later than 20 s
    final_rms: 0.0005        # m: and is below 0.5 mm at the end
    pose_error_after: 20.0   # s: pose errors averaged over [20 s, end]
