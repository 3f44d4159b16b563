# The closed loop of sim/launch.sh on the UR5e-like 6-DOF arm (config/robot_ur5e.yaml):
#   sim/launch.sh --headless --scenario closed_loop_ur5e
#   pbvs_experiment closed_loop_ur5e          (in process)
name: closed_loop_ur5e
description: "Closed loop in simulation on a 6-DOF UR5e-like arm: rough start, model learning under excitation, PBVS to the target."
kind: closed_loop
duration: 60.0
robot_sim: ../robot_sim_ur5e.yaml
camera_sim: ../camera_sim_ur5e.yaml
tracker: ../tracker.yaml
estimator: ../estimator_node_ur5e.yaml
controller: ../controller_ur5e.yaml
