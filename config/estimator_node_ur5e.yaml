# The estimator on the UR5e-like arm: estimator_node.yaml with that arm's kinematics.
extends: estimator_node.yaml
robot: robot_ur5e.yaml
