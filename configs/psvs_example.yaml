# HumanPT example config: the PSVS of the paper's rig, the example TOB, and the vision plugins.
# Used by `humanpt detect` and `psvs_render` (README). Keys of psvs/tob/detector are documented in
# docs/config.md.
plugins:
  search_path: []                      # extra plugin folders, relative to this file
  image_source: psvs_camera:files
  feature_detector: tob_detector:seed_cross
  pose_estimator: tob_pose:rigid_fit   # or tob_pose:eq78 (the paper's eq. 7-8)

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

render:                      # the synthetic renderer (psvs_render, simulator)
  background_grey: 20
  source_grey: 200
  noise_sigma: 2.0
