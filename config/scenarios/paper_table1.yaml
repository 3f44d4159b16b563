# The paper's Table 1 (section V.A): two well-separated views, a large translation between
# k = 1 and k = 2. Midpoint on views 1 and 2 against rough on view 2.
name: paper_table1
description: "Table 1: midpoint on two well-separated views (k = 1, 2) vs rough on view k = 2."
kind: two_view
camera: ../camera.yaml
robot: ../robot.yaml
target: ../target.yaml
estimator: ../estimator_paper_pairs.yaml
world:
  # The true target frame in the robot base. z_O points up; the plane of features 5, 1, 4
  # stands 15 mm above the table (feature 2 is 11.7 mm below that plane, on the body).
  X_BO: {translation: [0.35, -0.07, 0.015], rpy_deg: [20.0, 0.0, 0.0]}
noise:
  pixel_std: 0.5             # px
  encoder_resolution: 1.0e-4 # rad
trials: 100
seed: 1
two_view:
  views:                     # camera centre (m), looking straight down, turned by yaw_deg
    - {camera_position: [0.33, -0.06, 0.27], yaw_deg: 0.0}    # target right of centre
    - {camera_position: [0.43, -0.035, 0.27], yaw_deg: 0.0}   # 10.3 cm away: target left
