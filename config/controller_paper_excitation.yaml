# The controller as it landed before the excitation was planned from the target: the paper's
# ellipse fixed in B (section V.B), ten model updates or the converged flag, the gain of then
# and vpServo's least-squares step; for the comparison in docs/RESULTS.md ("Closed loop").
# (The servo's frame and feature, the camera and the target's centroid, are not an option.)
extends: controller.yaml
gain: {at_zero: 1.2, at_infinity: 0.4, slope_at_zero: 10.0}
task_priority: none
align_before_approach_deg: 0.0
excite:
  plan: base_ellipse
  model_converged: {use_flag: true, min_updates: 10}
