# pbvs_viewer: the camera image with the tracker's features, the estimator's predicted
# windows, the reprojected model and target axes, and a status line.
bus: bus.yaml                # the bus contract: time window, limits (authentication if keyed)
camera: camera.yaml          # intrinsics and X_EC, to reproject the estimated model
