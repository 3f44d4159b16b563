# The estimator as it was before X_EC was refined online and the still arm's frames were
# integrated: camera.yaml's X_EC throughout, the constant-velocity pose EKF at the goal too.
# For the comparison of docs/RESULTS.md ("A loop that survives a real calibration").
extends: estimator_node.yaml
estimator: estimator_moving_only.yaml
hand_eye: {enabled: false}
