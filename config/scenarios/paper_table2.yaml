# The paper's Table 2 (section V.A): two close views, a small rotation between k = 1 and
# k = 2 so that feature 4 barely moves in the image.
name: paper_table2
description: "Table 2: midpoint on two close views (small rotation) vs rough on view k = 2."
kind: two_view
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
two_view:
  views:
    # A 15 deg wrist roll: the camera, 45 mm off the roll axis at [0.325, -0.05], turns by
    # 15 deg and moves 11.7 mm.
    - {camera_position: [0.37, -0.05, 0.27], yaw_deg: 0.0}
    - {camera_position: [0.36847, -0.03835, 0.27], yaw_deg: 15.0}
