# A real camera behind the PSVS mirrors: `humanpt detect --config configs/camera_example.yaml --frames 100`
# reads 100 frames from the camera (Ctrl-C stops earlier) and prints the TOB found in each. The psvs
# section must hold YOUR rig's calibration (humanpt calibrate-psvs, docs/calibration.md; or psvs.from:
# that command's psvs.yaml); the numbers below are the paper's example rig. Keys: docs/config.md.
# For a video file instead of a camera: image_source: psvs_camera:video and image_source: {video: FILE}.
plugins:
  search_path: []                      # extra plugin folders, relative to this file
  image_source: psvs_camera:camera
  feature_detector: tob_detector:seed_cross
  pose_estimator: tob_pose:rigid_fit   # or tob_pose:eq78 (the paper's eq. 7-8)

image_source:
  device: /dev/video0       # or a camera index: 0
  fps: 30                   # Hz, as the camera accepts it (reported on stderr when it opens)
  auto_exposure: false      # manual exposure: the light sources must not saturate or fade with the scene
  exposure: 100             # driver units (V4L2 exposure_absolute: 100 us); short, so only the sources stay bright
  gain: 0                   # driver units; raise only when the sources are too dim at a short exposure
  bit_shift: 0              # 16-bit cameras: 8 (or 4 for 12-bit data) to make 8-bit images

psvs:
  image_width: 1280
  image_height: 1024
  au: 1400.0        # px
  av: 1400.0
  u0R: 636.2        # right virtual camera image centre, px
  v0R: 509.1
  u0L: 645.8        # left virtual camera image centre, px
  v0L: 511.4
  b: 100.0          # baseline, mm
  mirror_thickness: 1.0   # d, mm
  refraction_index: 1.5
  omega1_deg: 45.0

tob:
  sources:          # layout of the three light sources, mm, z = 0; A is the apex
    A: [10.0, 0.0, 0.0]
    B: [0.0, 30.0, 0.0]
    C: [20.0, 30.0, 0.0]
  source_diameter: 3.5

detector:
  centre: disc_fit          # fit each disc: 1.4x more accurate than the mean, ~3 us more per blob (docs/detector.md)
  threshold: 60
  invert: false
  threshold_mode: adaptive   # fixed uses `threshold`; adaptive follows uneven light and vignetting
  range_mm: [300, 1500]
  triangulation: ml          # or eq4 (the paper's closed form)
