# pbvs_arm_driver, the driver template for a real arm (lib/robot_driver/arm_driver.h,
# docs/hardware.md "A robot driver"): the link to the arm's controller and the driver
# contract it enforces in front of it. Units: s, Hz, rad, rad/s^2.

bus: bus.yaml                # the bus contract: time window, authentication, limits
robot: robot.yaml            # the arm: joint count, limits, max_velocity

arm: tcp:127.0.0.1:7700      # tcp:HOST:PORT or serial:DEVICE[:BAUD] (--arm overrides)
connect_timeout_s: 5         # s the controller may take to accept the link at start
status_rate_hz: 100          # Hz, READ polls, each one ROBOT_STATUS
reply_timeout_s: 0.02        # s a reply may take
max_missed_replies: 5        # READ replies missed in a row before an arm fault

command_expiry_s: 0.1        # s; older commands are stale, and after this long without one
                             # the arm is stopped (STOP) and holds
limit_margin: 0.01           # rad; targets clamped into [min + margin, max - margin]
max_step: derived            # rad per joint, or derived: v_max T + v_max^2 / (2 max_acceleration)
max_acceleration: 5.0        # rad/s^2, every joint: the arm's braking, for the derived max_step
velocity_filter_s: 0.01      # s, low-pass time constant of the velocity from the readings
