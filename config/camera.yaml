# Wrist camera: intrinsics, hand-eye calibration and pixel noise (lib/config/camera_config.h).
# Frames (docs/DESIGN.md): E the end-effector flange, C the camera (x right, y down, z along the
# optical axis). SI units: m and rad, or degrees under keys ending in _deg.

# Pinhole u = u0 + px X/Z, v = v0 + py Y/Z, all in pixels. Instead of these keys the section
# may read {visp_xml: camera_visp.xml, camera_name: pbvs_wrist_camera} to use a ViSP
# calibration file (path relative to this file).
intrinsics:
  px: 800.0
  py: 800.0
  u0: 320.0
  v0: 240.0
  width: 640
  height: 480

# Pose of the camera frame C in the flange frame E. rpy = [phi, theta, psi] with
# R_EC = Rz(phi) Ry(theta) Rx(psi), so [90, 0, 0] turns the camera 90 deg about the flange z
# axis and keeps its optical axis along flange z; the lens sits 45 mm off the axis, 30 mm out.
X_EC:
  translation: [0.0, 0.045, 0.03]  # m
  rpy_deg: [90.0, 0.0, 0.0]

# Standard deviation of the feature measurement noise on u and v (px).
pixel_noise_std: 0.5
