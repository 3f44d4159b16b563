# pbvs_controller (lib/control/controller_config.h): PBVS of the flange towards the target.
# SI units (m, rad, s) except keys ending in _deg. Frames (docs/DESIGN.md): B base, E flange,
# C camera, O target; E* is the flange where it should end up.
bus: bus.yaml                # the bus contract: time window, authentication, limits
robot: robot.yaml              # the arm (DH, joint limits, max_velocity, home)
camera: camera.yaml            # X_EC and the intrinsics (the features' predicted images)
target: target.yaml            # optional: the dot sizes, so the excitation keeps dots apart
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
#             + at_infinity, x = |(L eJe)^+ e|_inf (ViSP's vpAdaptiveGain): firm near the goal,
# where the steps are small. Write {constant: 0.5} for a constant gain. Bounded by the loop's
# delay: e' = -lambda e(t - tau) keeps a phase margin of pi/2 - lambda tau, so 60 deg needs
# lambda <= (pi / 6) / tau; with tau = 67 ms (the pose is of an image one frame period old
# plus the ~35 ms p99 exposure-to-command latency of the processes) that is 7.8 1/s. at_zero
# takes half of it (a margin of 75 deg, still 60 deg at twice the delay); far away the
# velocity limits below bound the step anyway.
gain: {at_zero: 4.0, at_infinity: 2.0, slope_at_zero: 10.0}   # 1/s

# translation_first: the translation converges exactly and the rotation with the joints it
# leaves free (a 5-joint arm cannot tilt its flange across its arm plane, so the least-squares
# step of `none`, vpServo's, trades millimetres of position for an unreachable tilt of the
# estimate). On a 6-joint arm both give the same step.
task_priority: translation_first

# The servo moves the camera so that the model's centroid moves on a straight line in the
# image (lib/control/pbvs_law.h); while the rotation left exceeds this it turns about the
# target at the distance it is at before closing in, so the target is not turned while it
# fills the image near the goal.
align_before_approach_deg: 10.0

# CONVERGED once the flange motion the servo still has to make is <= translation and
# rotation_deg for `samples` poses in a row (on a goal the arm can reach, that is the estimated
# |p_E*E| and |theta u|; an error the joints cannot take out, a tilt a 5-joint arm lacks,
# makes no motion and must be within the reachability tolerances below). The law keeps regulating there, so the arm ends where the estimate
# says the goal is, not anywhere within these tolerances.
convergence: {translation: 0.0005, rotation_deg: 0.5, samples: 3}

# SERVO and CONVERGED hold while a TRACKING pose was updated from fewer features than this:
# three points leave up to four poses (P3P), four in general position one; with fewer the
# pose is the filter's prediction, and servoing on it can drive the target out of view.
# After a re-initialisation (a new model version whose TARGET_MODEL is not converged) the
# controller excites again before it servoes.
min_pose_features: 4

# HOLD when the TARGET_POSE is older than `pose` (its image utime against the newer of now
# and the latest ROBOT_STATUS utime), or the ROBOT_STATUS older than `robot_status`. While
# servoing, a pause in the poses longer than `command_keepalive` repeats the last command,
# so the robot's own command timeout (robot_sim.yaml: 0.1 s) does not fire first.
# `pose` is the delay the servo tolerates: e' = -lambda e(t - tau) keeps a phase margin of
# pi/2 - lambda tau, at least 45 deg at the gain's largest lambda (at_zero, 4 1/s) while
# tau <= (pi / 4) / 4 = 0.196 s; an older pose is not servoed on. `robot_status`: 20 periods
# of the 100 Hz ROBOT_STATUS. Both hold under load because the launcher gives the loop
# priority (docs/DESIGN.md, "Load"), not because they are loose.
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

# Before servoing: motion that gives the model estimator parallax, until TARGET_MODEL says
# the model has converged (`converged`: every coordinate's std below the estimator's
# model_converged_std, estimator.yaml), or update_count >= min_updates if that is > 0.
# plan: target (the default) puts the camera on a cone around the line of sight to the
#   estimated target centre, at the depth it starts from, the optical axis on the target
#   (lib/control/target_excitation.h). `parallax_deg` is the angle at the target between views
#   half a period apart along the image's u and v axes, so the amplitude follows the depth.
#   Every feature's predicted image stays image_margin_px inside the image and
#   min_separation_px (plus the dots' radii) from the others, every joint within its limits
#   and velocity_factor of its speed; where that fails the parallax shrinks by shrink_factor
#   down to min_scale, and the log and PBVS_STATUS say why. Re-planned on a new model (at
#   most every replan_period); the cone's centre follows the estimate at no more than
#   centre_speed; the view turns about the line of sight towards the goal's roll. Needs a
#   TRACKING pose.
# plan: base_ellipse is the paper's motion (section V.B, as config/excite.yaml): the camera
#   centre on `motion`, an ellipse fixed in B, after approach_time; it may run while the
#   estimate is still INITIALISING (while_initialising; a two-view estimator start needs it).
# LOST or a stale pose holds either. Servoing always needs a TRACKING estimate.
excite:
  enabled: true
  plan: target
  target:
    parallax_deg: [24.0, 16.0]   # deg, along the image's u and v axes
    period: 4.0                  # s: the model EKF's pairs 60 frames (2 s) apart are opposite
    ramp_time: 1.0               # s, from rest to the full amplitude
    image_margin_px: 20.0        # px
    min_separation_px: 4.0       # px, between two dots' discs
    min_scale: 0.25
    shrink_factor: 0.8
    centre_speed: 0.02           # m/s
    # The depth changes by depth_amplitude (at twice the cone's frequency) and the aim
    # point circles the centre by aim_amplitude (three times): without them X_EC's
    # translation along the optical axis is not observable from the target
    # (docs/decoupled_ekf.md, "Hand-eye observability"). 0: the plain cone.
    depth_amplitude: 0.04         # m
    aim_amplitude: 0.02           # m
    roll_amplitude_deg: 20.0      # deg, once per period, about the line of sight
    replan_period: 1.0           # s, at most one re-plan per this (a plan is costly)
  while_initialising: true       # base_ellipse only
  approach_time: 3.0             # s, base_ellipse: shortest move to the ellipse start
  motion:                        # base_ellipse
    center: [0.379, -0.047, 0.27]   # m, camera centre, in the base frame B
    radii: [0.05, 0.03]             # m, along x_B and y_B
    period: 4.0                     # s
    yaw_deg: 0.0                    # camera yaw about the vertical, looking straight down
  model_converged: {use_flag: true, min_updates: 0}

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
  # A 5-joint arm lacks one rotation at every pose: a goal it can reach only with that
  # rotation released (the servo point exact, the rest as close as the joints allow) is
  # accepted and the release reported (docs/closed_loop.md, "A goal the arm can reach"), up
  # to this much; 0 refuses any rotation beyond rotation_tolerance_deg.
  max_released_rotation_deg: 30.0  # deg
  recheck_period: 1.0          # s
