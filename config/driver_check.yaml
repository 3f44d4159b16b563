# What pbvs_driver_check holds a robot driver to (lib/robot_driver/driver_check_config.h,
# docs/hardware.md "pbvs_driver_check"). Units: s, Hz, rad.

bus: bus.yaml                # the bus contract (signatures, time window, health period)
robot: robot.yaml            # the arm the driver drives: joint count, limits, max_velocity

command_expiry_s: 0.1        # s; the driver must refuse older commands and HOLD after this
                             # long without one (robot_sim.yaml's command_expiry_s)
command_rate_hz: 50          # Hz, the check's fresh commands (the controller's command rate)
# The estimator interpolates the encoders to each image's exposure time: at 50 Hz and the
# arm's 5 rad/s^2 the interpolation error is a T^2 / 8 = 0.25 mrad.
min_status_rate_hz: 50       # Hz, ROBOT_STATUS at least this often
max_stamp_age_s: 0.05        # s, receipt - utime: the stamp is the bus clock, and recent
# A stamp error of 2 ms at the arm's 2 rad/s is 4 mrad: 1.2 mm at the 0.3 m lever of the
# wrist camera, as much as the pixel noise. Judged on the motion of the move phase.
max_stamp_error_s: 0.002     # s, 90th percentile of the time-equivalent stamp error
hold_allowance_s: 0.03       # s beyond the expiry for HOLD to show (a status period + slack)
joint: 0                     # the joint the check moves (index in the robot config)
move_rad: 0.3                # rad, the step it moves it by (toward the middle of its range)
startup_timeout_s: 10        # s, launch to the first ROBOT_STATUS
sigint_timeout_s: 2          # s, SIGINT to exit
stale_age_s: 0.3             # s, age of the stale commands (> expiry, < the bus window)
