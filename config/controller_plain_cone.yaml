# config/controller.yaml with the plain cone of excitation: no depth change, aim wobble or
# roll about the line of sight (the excitation before X_EC was refined from the target), and
# no rotation released from the goal. For the comparison of docs/RESULTS.md.
extends: controller.yaml
excite:
  target: {depth_amplitude: 0.0, aim_amplitude: 0.0, roll_amplitude_deg: 0.0}
reachability: {max_released_rotation_deg: 0.0}
