# The robot sim (pbvs_robot_sim, sim/robot/robot_sim_config.h): a stand-in for the arm and
# its controller on ROBOT_COMMAND / ROBOT_STATUS / SIM_ROBOT_TRUTH. The arm itself (DH table,
# joint limits, max_velocity, home_position, encoder_resolution) comes from the robot config.
# Units: rad, rad/s, rad/s^2, s, Hz.

bus: bus.yaml                # the bus contract: time window, authentication, limits
robot: robot.yaml            # robot config, relative to this file

servo_rate_hz: 1000          # Hz, joint servo tick rate (1000 .. 10000)
status_rate_hz: 100          # Hz, ROBOT_STATUS (1 .. 1000, <= servo_rate_hz)
truth_rate_hz: 100           # Hz, SIM_ROBOT_TRUTH (same range; default: status_rate_hz)

max_acceleration: 5.0        # rad/s^2, every joint (max_velocity is per joint, robot config)
command_expiry_s: 0.1        # s; older commands are stale, and after this long without a
                             # command the arm stops and holds
limit_margin: 0.01           # rad; commands are clamped into [min + margin, max - margin]
max_step: derived            # rad per joint, or 'derived': v_max * command_expiry_s +
                             # v_max^2 / (2 max_acceleration), the farthest a target can lead
                             # the measured joint and still be a step of a path; further
                             # targets are pulled to it (robot_driver/driver_contract.h)

encoder_noise_std: 0.0       # rad, Gaussian noise before quantisation (0 = none)
seed: 0                      # of the encoder noise
velocity_filter_s: 0.01      # s, low-pass time constant of the encoder velocity estimate

start: home                  # 'home' (robot config home_position) or [q1, ..., q5] in rad
