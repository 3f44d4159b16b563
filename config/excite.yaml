# pbvs_excite: commands the paper's periodic excitation motion (section V.B) on ROBOT_COMMAND.
bus: bus.yaml                  # the bus contract (time window, authentication, limits)
robot: robot.yaml              # the arm (DH, limits, home)
camera: camera.yaml            # for X_EC: the ellipse is the camera centre's path
command_rate_hz: 100           # Hz
approach_time: 3.0             # s spent moving from the current position to the ellipse start
motion:
  center: [0.379, -0.047, 0.27]   # m, camera centre, in the base frame B
  radii: [0.05, 0.03]             # m, along x_B and y_B
  period: 4.0                     # s
  yaw_deg: 0.0                    # camera yaw about the vertical, looking straight down
