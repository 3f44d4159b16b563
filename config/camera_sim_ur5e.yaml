# The camera sim on the UR5e-like arm: camera_sim.yaml with that arm and the paper's target
# placed as far from the home view's centre as camera_sim.yaml's is from the CRS arm's.
extends: camera_sim.yaml
robot: robot_ur5e.yaml
X_BO: {translation: [0.374, -0.07, 0.015], rpy_deg: [20.0, 0.0, 0.0]}
