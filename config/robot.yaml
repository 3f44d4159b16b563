# The arm: a CRS A255 / SRS-M1A-like 5-DOF arm (waist, shoulder, elbow, wrist pitch, wrist
# roll) in standard Denavit-Hartenberg parameters,
#   X_{i-1,i} = Rz(theta_offset + q_i) Tz(d) Tx(a) Rx(alpha).
# Dimensions are approximate (A255: base height ~0.254 m, upper arm ~0.254 m, forearm
# ~0.254 m, wrist centre to flange ~0.05 m); the limits and speeds are plausible, not the
# vendor's figures.
#
# Frames (docs/DESIGN.md): B the robot base, on the table top (z up, x forward); E the flange,
# z_E along the wrist roll axis, out of the flange.
# The offsets make q = 0 the A255's "ready" pose: upper arm vertical, forearm horizontal
# forward, flange pointing straight down (z_E = -z_B). Positive shoulder, elbow and wrist
# pitch angles lift their links; the flange points straight down whenever
# shoulder + elbow + wrist_pitch = 0.
# Units: m, rad, rad/s.

joints:
  - name: waist
    a: 0.0                         # m, link length along x_i
    alpha: 1.5707963267948966      # rad, link twist about x_i (shoulder axis horizontal)
    d: 0.254                       # m, link offset along z_{i-1} (shoulder height)
    theta_offset: 0.0              # rad, added to the joint angle
    min_position: -3.0543261909900767  # rad (-175 deg)
    max_position: 3.0543261909900767   # rad (+175 deg)
    max_velocity: 2.0              # rad/s
  - name: shoulder
    a: 0.254                       # m, upper arm
    alpha: 0.0                     # rad
    d: 0.0                         # m
    theta_offset: 1.5707963267948966   # rad, upper arm vertical at q = 0
    min_position: -1.9198621771937625  # rad (-110 deg, leaning forward)
    max_position: 1.9198621771937625   # rad (+110 deg, leaning back)
    max_velocity: 2.0              # rad/s
  - name: elbow
    a: 0.254                       # m, forearm (elbow to wrist centre)
    alpha: 0.0                     # rad
    d: 0.0                         # m
    theta_offset: -1.5707963267948966  # rad, forearm horizontal at q = 0
    min_position: -2.2689280275926285  # rad (-130 deg)
    max_position: 2.2689280275926285   # rad (+130 deg)
    max_velocity: 2.0              # rad/s
  - name: wrist_pitch
    a: 0.0                         # m
    alpha: 1.5707963267948966      # rad, turns z onto the wrist roll axis
    d: 0.0                         # m
    theta_offset: 0.0              # rad, flange down when the forearm is horizontal
    min_position: -1.9198621771937625  # rad (-110 deg)
    max_position: 1.9198621771937625   # rad (+110 deg)
    max_velocity: 2.5              # rad/s
  - name: wrist_roll
    a: 0.0                         # m
    alpha: 0.0                     # rad
    d: 0.05                        # m, wrist centre to flange
    theta_offset: 0.0              # rad
    min_position: -3.141592653589793   # rad (-180 deg)
    max_position: 3.141592653589793    # rad (+180 deg)
    max_velocity: 3.0              # rad/s

# DH frame 0 in B and the flange E in the last DH frame. rpy = (phi, theta, psi) in rad with
# R = Rz(phi) Ry(theta) Rx(psi) (the paper's convention, docs/DESIGN.md).
X_B0:
  translation: [0.0, 0.0, 0.0]     # m
  rpy: [0.0, 0.0, 0.0]             # rad
X_NE:
  translation: [0.0, 0.0, 0.0]     # m
  rpy: [0.0, 0.0, 0.0]             # rad

# Start configuration (rad): shoulder -35 deg, elbow +10 deg, wrist pitch +25 deg, so the
# upper arm is 55 deg above horizontal, the forearm 25 deg below it and the flange points
# straight down, 0.376 m in front of the waist axis and 0.305 m above the table:
#   X_BE = {p_BE = [0.37589, 0, 0.30472] m, R_BE = diag(1, -1, -1)}.
home_position: [0.0, -0.6108652381980153, 0.17453292519943295, 0.4363323129985824, 0.0]

# Joint encoder quantisation, rad (the sim rounds the measured angles to this step).
encoder_resolution: 1.0e-4
