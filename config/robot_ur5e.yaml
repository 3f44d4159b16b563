# A second arm: a UR5e-like 6-DOF arm in standard Denavit-Hartenberg parameters,
#   X_{i-1,i} = Rz(theta_offset + q_i) Tz(d) Tx(a) Rx(alpha),
# with Universal Robots' published DH table for the UR5e (d1 0.1625, a2 -0.425, a3 -0.3922,
# d4 0.1333, d5 0.0997, d6 0.0996 m) and its joint ranges (+-360 deg) and speeds (180 deg/s),
# the ones the controller and the sims read; nothing else of the robot is modelled.
# Frames (docs/DESIGN.md): B the robot base on the table top (z up), E the tool flange (z_E out
# of it). Units: m, rad, rad/s.

joints:
  - {name: shoulder_pan, a: 0.0, alpha: 1.5707963267948966, d: 0.1625, theta_offset: 0.0,
     min_position: -6.283185307179586, max_position: 6.283185307179586, max_velocity: 3.141592653589793}
  - {name: shoulder_lift, a: -0.425, alpha: 0.0, d: 0.0, theta_offset: 0.0,
     min_position: -6.283185307179586, max_position: 6.283185307179586, max_velocity: 3.141592653589793}
  - {name: elbow, a: -0.3922, alpha: 0.0, d: 0.0, theta_offset: 0.0,
     min_position: -6.283185307179586, max_position: 6.283185307179586, max_velocity: 3.141592653589793}
  - {name: wrist_1, a: 0.0, alpha: 1.5707963267948966, d: 0.1333, theta_offset: 0.0,
     min_position: -6.283185307179586, max_position: 6.283185307179586, max_velocity: 3.141592653589793}
  - {name: wrist_2, a: 0.0, alpha: -1.5707963267948966, d: 0.0997, theta_offset: 0.0,
     min_position: -6.283185307179586, max_position: 6.283185307179586, max_velocity: 3.141592653589793}
  - {name: wrist_3, a: 0.0, alpha: 0.0, d: 0.0996, theta_offset: 0.0,
     min_position: -6.283185307179586, max_position: 6.283185307179586, max_velocity: 3.141592653589793}

X_B0: {translation: [0.0, 0.0, 0.0], rpy: [0.0, 0.0, 0.0]}
X_NE: {translation: [0.0, 0.0, 0.0], rpy: [0.0, 0.0, 0.0]}

# Start configuration (rad), by inverse kinematics: the flange pointing straight down,
# 0.40 m in front of the base axis and 0.305 m above the table (as robot.yaml's home, 2.4 cm
# further out), X_BE = {p_BE = [0.40, 0, 0.305] m, R_BE = diag(1, -1, -1)}.
home_position: [2.8018441311, -1.74279705932, 2.20995881676, -2.03795808423, -1.57079632679, -1.91054484928]

encoder_resolution: 1.0e-4
