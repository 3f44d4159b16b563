# The simulated wrist camera (pbvs_camera_sim; sim/camera/camera_sim_config.h). It renders the
# target from the true joint angles (SIM_ROBOT_TRUTH) with OSMesa and publishes CAMERA_IMAGE
# and SIM_TRUTH. Frames (docs/DESIGN.md): B the robot base (z up, table top at z_B = table_height),
# O the target. SI units: m, s; degrees only under keys ending in _deg.

bus: bus.yaml                # the bus contract: time window, authentication, limits
camera: camera.yaml   # intrinsics and hand-eye X_EC (paths relative to this file)
robot: robot.yaml     # the arm, for X_BE(q)
target: target.yaml   # the features, their dot sizes and the frame features

# The world; keep it equal to the scenario being run (config/scenarios/paper_dekf.yaml).
X_BO: {translation: [0.35, -0.07, 0.015], rpy_deg: [20.0, 0.0, 0.0]}
table_height: 0.0        # m

# Markers: `dots` (a dark disc of each feature's dot_diameter, for the blob tracker) or
# `apriltag` (a tag36h11 tag per feature, ID = label, centred on the feature point).
mode: dots
# m; AprilTag mode: edge of each tag's black square (ViSP's tag size; the white border adds
# a quarter). The paper's features 1 and 2 are 15 mm apart, so tags above ~0.0108 m overlap
# and are refused.
tag_size: 0.008
# Chessboard mode (--mode chessboard, pbvs_calibrate_camera's test scene): instead of the
# target, a calibration chessboard in the target's plane centred on X_BO's origin, with
# board_inner_corners [cols, rows] board_square apart and a white margin of one square.
board_inner_corners: [9, 6]
board_square: 0.009             # m

frame_rate: 30.0         # Hz
supersampling: 3         # sub-pixels per pixel and axis for antialiasing, 1..8
noise_std: 2.0           # grey levels, additive Gaussian (0 = off)
blur_sigma: 0.0          # px, Gaussian blur (0 = off)
seed: 1                  # noise seed

# Timing: a frame is exposed exposure_delay before its tick (so the robot truth bracketing
# it has arrived), waits up to truth_timeout for that truth, and is skipped if the two
# samples around the exposure are more than max_truth_gap apart.
exposure_delay: 0.02     # s
truth_timeout: 0.02      # s, < 1 / frame_rate
max_truth_gap: 0.05      # s

# Looks. Albedos are grey levels in [0, 1]; a face's shade is
# albedo * (ambient + diffuse * max(0, n . light_direction_B)).
appearance:
  table_gray: 0.5
  table_texture_contrast: 0.0   # faint smooth table texture, 0..0.5 (0 = plain, fastest)
  table_texture_period: 0.2     # m
  post_gray: 0.7
  plate_gray: 0.85
  dot_gray: 0.06                # off black so sensor noise is not clipped
  tag_black_gray: 0.06
  tag_white_gray: 0.92
  plate_scale: 1.5              # dots mode: plate side / dot diameter
  tag_plate_margin: 0.0005      # m, plate beyond a tag's white border
  plate_thickness: 0.002        # m
  post_scale: 0.6               # post side / plate side
  min_clearance: 0.0005         # m, gap required between two plates
  ambient: 0.7
  diffuse: 0.3
  light_direction_B: [0.3, 0.2, 1.0]   # towards the light, in B
  disc_segments: 96
