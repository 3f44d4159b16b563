name: random_scenes
description: "The decoupled EKF from the rough start on random scenes: targets of 4-8 features 4-15 cm across with heights 0-4 cm and random frame features, random placements and yaws, ellipse, cone and joint-sine motions, random intrinsics and X_EC, ROBOT_STATUS at 50-1000 Hz off the exposures' grid, 14-20 bit encoders; the bundle adjustment over every image and the ideal-model pose EKF alongside."
kind: dekf
# The CRS arm and the estimator the loop ships with; camera, target and placement are
# only the defaults every scene is drawn around (camera.X_EC, X_BO's position).
camera: ../camera.yaml
robot: ../robot.yaml
target: ../target.yaml
estimator: ../estimator.yaml
world:
  X_BO: {translation: [0.35, -0.07, 0.015], rpy_deg: [0.0, 0.0, 0.0]}
noise:
  pixel_std: 0.5             # px
trials: 200                  # scenes, seeds seed..seed+199
seed: 1
dekf:
  duration: 60.0             # s
  camera_rate: 30.0          # Hz
  motion:                    # unused: each scene draws its own
    center: [0.35, -0.07, 0.27]
    radii: [0.05, 0.03]
    period: 4.0
  evaluation:
    converge_rms: 0.001      # m: "below 1 mm" from then on
    pose_error_after: 20.0   # s: pose errors averaged over [20 s, end]
  scene_distribution:
    features: [4, 8]
    extent: [0.04, 0.15]     # m
    max_height: 0.04         # m
    fov_deg: [40.0, 70.0]
    fill: [0.3, 0.6]
    parallax_deg: [10.0, 25.0]
    period: [3.0, 8.0]       # s
    status_rate_hz: [50.0, 1000.0]
    encoder_bits: [14, 20]
    families: "ellipse, cone, joint_sines"
