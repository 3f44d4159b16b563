# The robot sim with the UR5e-like 6-DOF arm (config/robot_ur5e.yaml): robot_sim.yaml otherwise.
extends: robot_sim.yaml
robot: robot_ur5e.yaml
