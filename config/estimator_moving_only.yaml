# config/estimator.yaml without the still arm's integration (pose_ekf.still_*): the pose EKF
# keeps its constant-velocity process noise at the goal (docs/decoupled_ekf.md, "A precise
# finish").
extends: estimator.yaml
pose_ekf: {still_translation: 0.0, still_rotation: 0.0}
