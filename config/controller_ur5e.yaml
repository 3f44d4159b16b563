# The controller on the UR5e-like arm: controller.yaml with that arm (the goal X_EO* is
# relative to the target, so it stays; so does the camera mount of camera.yaml).
extends: controller.yaml
robot: robot_ur5e.yaml
excite:
  motion: {center: [0.40, -0.045, 0.27], radii: [0.05, 0.03], period: 4.0, yaw_deg: 0.0}
