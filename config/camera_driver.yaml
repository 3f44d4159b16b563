# The real camera process (pbvs_camera, lib/camera_driver/, docs/hardware.md): which camera
# and bus configs it uses (paths relative to this file), and how it stamps and paces frames.
# The source itself is chosen on the command line: pbvs_camera --source v4l2:/dev/video0.
# Units: s, Hz as the keys say.

bus: bus.yaml                # the bus contract: time window, authentication, limits
camera: camera.yaml          # the intrinsics the images must match (size checked), X_EC

# s from the middle of the exposure to the driver's stamp: V4L2 stamps a buffer when its
# transfer ends, libdc1394 likewise, so this is about half the exposure time plus the
# sensor's readout and the transfer. No driver reports it: measure it once (a LED blinking
# on a known clock, or the camera's datasheet) and set it here. 0 takes the stamp as the
# exposure, which makes every image look that much younger than it is.
exposure_to_stamp_s: 0.0
# A driver stamp further than this from the time the frame was received is not trusted (a
# driver on another clock): the receipt time is used instead, and the frame counted.
max_stamp_error_s: 1.0
# A live camera that delivers nothing for this long has stalled: the process exits with 3.
stall_timeout_s: 2.0
# Recordings (file:, folder:) are played at this rate and stamped with the playback time.
playback_rate_hz: 30.0
loop: false                  # a recording starts again at its end
