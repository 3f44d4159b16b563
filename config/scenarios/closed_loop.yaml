# The closed loop of sim/launch.sh: the simulated arm and camera, the dot tracker, the
# decoupled-EKF estimator and the PBVS controller. The arm first excites (the paper's
# periodic motion) until the model converges, then servos to the desired pose.
name: closed_loop
description: "Closed loop in simulation: rough start, model learning under excitation, PBVS to the target."
kind: closed_loop
duration: 60.0                 # s, for headless runs (sim/launch.sh --duration overrides)
robot_sim: ../robot_sim.yaml
camera_sim: ../camera_sim.yaml
tracker: ../tracker.yaml
estimator: ../estimator_node.yaml
controller: ../controller.yaml
