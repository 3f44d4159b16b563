# pbvs_controller (lib/control/controller_config.h): PBVS of the flange towards the target.
# SI units (m, rad, s) except keys ending in _deg. Frames (DESIGN.md): B base, E flange,
# C camera, O target; E* is the flange where it should end up.
robot: robot.yaml              # the arm (DH, joint limits, max_velocity, home)
camera: camera.yaml            # X_EC: the excitation ellipse is the camera centre's path
command_rate_hz: 50            # Hz, excitation and hold commands (servo commands: every pose)
status_rate_hz: 10             # Hz, PBVS_STATUS at least this often (also on every pose)

# The goal: the target O in the desired flange frame E*, X_E*O. The servo drives the
# estimated X_EO to it; PBVS_STATUS reports X_E*E = X_E*O * X_EO^-1 in E*.
# Chosen for the table target of config/scenarios/paper_dekf.yaml (X_BO translation
# [0.35, -0.07, 0.015] m, rpy [20, 0, 0] deg): the camera looks straight down from 0.15 m
# above the dots' centroid (O coordinates [0.0362, 0.0101, 0.0038] m), the closest distance
# at which target.yaml's dot sizes still tell the dots apart, with the target's x axis along
# the image u axis: R_CO* = Rx(180 deg), so with X_EC of camera.yaml R_EO* = Rz(90 deg)
# Rx(180 deg) and p_EO* = p_EC + R_EC p_CO*. p_CO* is shifted 7 mm off the centroid so the
# five dots' image is centred: u 155..484, v 125..354 px of 640 x 480. The target is then
# 0.184 m in front of the flange. The flange points straight down, which the 5-joint arm
# reaches at any waist angle, so the goal is reachable wherever the target lies flat within
# the workspace (checked at run time against the located target).
desired:
  X_EO: {translation: [-0.0154, 0.0132, 0.1838], rpy_deg: [90.0, 0.0, 180.0]}

# lambda(x) = (at_zero - at_infinity) exp(-slope_at_zero x / (at_zero - at_infinity))
#             + at_infinity, x = |(L eJe)^+ e|_inf (ViSP's vpAdaptiveGain): gentle far away,
# firm near the goal. Write {constant: 0.5} for a constant gain.
gain: {at_zero: 1.2, at_infinity: 0.4, slope_at_zero: 10.0}   # 1/s

# CONVERGED once the estimated |p_E*E| <= translation and |theta u| <= rotation_deg for
# `samples` poses in a row; the controller then holds that position.
convergence: {translation: 0.0005, rotation_deg: 0.5, samples: 3}

# HOLD when the TARGET_POSE is older than `pose` (its image utime against the newer of now
# and the latest ROBOT_STATUS utime), or the ROBOT_STATUS older than `robot_status`. While
# servoing, a pause in the poses longer than `command_keepalive` repeats the last command,
# so the robot's own command timeout (robot_sim.yaml: 0.1 s) does not fire first.
timeouts: {pose: 0.2, robot_status: 0.2, command_keepalive: 0.05}   # s

# q_cmd = q_measured + q_dot * dt with dt the interval between poses; the nominal is used
# for the first pose and for intervals longer than max.
pose_period: {nominal: 0.0333333, max: 0.1}     # s

# Every joint's speed at most velocity_factor * max_velocity (q_dot scaled as a whole);
# positions clamped position_margin inside the joint limits. q_measured above is the last
# command when the arm is within command_base_tolerance of it: with 1e-4 rad encoders
# (robot.yaml) steps below half a count would otherwise round away and stall the servo
# about 0.7 mm short of the goal.
limits: {velocity_factor: 0.5, position_margin: 0.05, command_base_tolerance: 0.001}  # -, rad

# Before servoing: the paper's periodic motion (section V.B, as config/excite.yaml) until the
# model estimator has converged (TARGET_MODEL.converged, or update_count >= min_updates).
# It may start and run while the estimate is still INITIALISING (while_initialising; the
# motion does not use the pose, and a two-view estimator start needs it); LOST or a stale
# pose holds it. Servoing always needs a TRACKING estimate.
excite:
  enabled: true
  while_initialising: true
  approach_time: 3.0           # s, shortest move from where the arm is to the ellipse start
  motion:
    center: [0.379, -0.047, 0.27]   # m, camera centre, in the base frame B
    radii: [0.05, 0.03]             # m, along x_B and y_B
    period: 4.0                     # s
    yaw_deg: 0.0                    # camera yaw about the vertical, looking straight down
  model_converged: {use_flag: true, min_updates: 10}

# Refuse to servo (HOLD, with the reason on PBVS_STATUS) unless the goal flange pose
# X_BE* = X_BE(q) X_EO X_EO*^-1 has an inverse-kinematics solution within these tolerances
# and limit_margin inside the joint limits; re-checked every recheck_period while refused.
# At start-up, X_EO* must put the target min_target_depth in front of the camera and within
# the arm's reach, else the controller stays in WAIT for good.
reachability:
  min_target_depth: 0.05       # m
  position_tolerance: 0.002    # m
  rotation_tolerance_deg: 1.0  # deg
  limit_margin: 0.05           # rad
  recheck_period: 1.0          # s
