# pbvs_tracker: CAMERA_IMAGE -> IMAGE_FEATURES (lib/tracking/tracker_config.h).
# Pixel values are in the bus convention of image_feature_t (origin at the top-left corner of
# the top-left pixel). Every key but `target` is optional; the values below are the defaults.

# Front-end: `dots` (dark dots of distinct sizes, vpDot2) or `apriltag` (tag36h11, tag ID =
# label). --mode on the command line overrides it.
bus: bus.yaml                # the bus contract: time window, authentication, limits
camera: camera.yaml          # its image size bounds CAMERA_IMAGE (relative to this file)
mode: dots

# Labels and dot diameters (the dots are labelled by size), relative to this file.
target: target.yaml

# s; a FEATURE_PREDICTION whose utime is further than this from the image's is ignored.
prediction_max_age_s: 0.1

dots:
  # Gray level at or below which a pixel is dark at detection, or `auto`: Otsu's threshold,
  # then (if that does not label) Otsu's threshold of the dark pixels, for a mid-grey table
  # around the plates. Tracked dots then use the midpoint of their own surround and dot levels.
  threshold: auto
  # Label by area rank only if each sorted dot area is >= this factor above the previous one;
  # otherwise report the dots not found. The target's dots (6..10 mm) give 1.23..1.36 head on.
  area_ratio_threshold: 1.12
  min_area_px: 20         # px; dark blobs outside [min, max] are not dots
  max_area_px: 20000      # px
  min_fill_ratio: 0.5     # blob area / bounding box area (a disc gives 0.785)
  max_aspect_ratio: 3.0   # bounding box long side / short side
  # A tracked dot whose area changes by more between frames is lost; must stay below
  # area_ratio_threshold so that a track cannot slip onto the dot of the next size.
  max_area_change: 1.08
  max_motion_px: 20       # px per frame without a prediction
  default_window_half_size_px: 20  # px; for a prediction that gives no window
  border_margin_px: 2     # px; a dot this close to the image border is lost (clipped)
  subpixel_refinement: true  # grey-weighted centroid on top of vpDot2's
  # px; largest margin of the refinement window beyond the dot's ellipse (smaller dots get
  # 0.3 of their radius, at least 1.5 px, so the window stays on the plate around the dot)
  refine_margin_px: 3.0
  min_contrast: 20        # gray levels between a dot and its background
  # vpDot2 shape test (0 = off, 1 = strictest): it samples the surround on the dot's ellipse
  # grown by 2 - precision, which 0.8 keeps on a plate 1.5 dot diameters across.
  ellipsoid_shape_precision: 0.8
  ellipsoid_bad_points_fraction: 0.1  # of its 20 samples
  size_precision: 0.65    # vpDot2 size test against the previous frame

apriltag:
  # Quads are searched on an image decimated by this factor; with refine_edges the corners
  # are still fitted at full resolution (2: ~4x faster than 1, same centre accuracy).
  quad_decimate: 2.0
  quad_sigma: 0.0         # px of Gaussian blur before the quad search
  num_threads: 1
  refine_edges: true      # fit the edges on the full-resolution image
  decode_sharpening: 0.25
  centre: diagonals       # diagonals (corner diagonals' intersection) | detector
