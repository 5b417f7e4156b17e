# Experiment 3 of the paper in simulation: the needle tip driven round a trapezium-shaped piece
# (b1 = 451 mm, b2 = 361 mm, h = 45 mm) in a vertical plane facing the robot; the tip is 60 mm behind G.
plugins:
  image_source: sim_world:scene
  feature_detector: tob_detector:seed_cross
  pose_estimator: tob_pose:rigid_fit
  robot: sim_robot:puma762

psvs:
  image_width: 1280
  image_height: 1024
  au: 1400.0
  av: 1400.0
  u0R: 636.2
  v0R: 509.1
  u0L: 645.8
  v0L: 511.4
  b: 100.0
  mirror_thickness: 1.0
  refraction_index: 1.5
  omega1_deg: 45.0

tob:
  sources:
    A: [10.0, 0.0, 0.0]
    B: [0.0, 30.0, 0.0]
    C: [20.0, 30.0, 0.0]
  source_diameter: 3.5
  tip: [0, 0, 60]           # ^G t_P: the needle tip on the w axis, behind the light face

detector:
  centre: disc_fit          # fit each disc: 1.4x more accurate than the mean, ~3 us more per blob (docs/detector.md)
  threshold_mode: adaptive
  range_mm: [300, 1500]

render:
  background_grey: 20
  source_grey: 200
  noise_sigma: 2.0
  blur_sigma_px: 0.5
  noise_everywhere: false   # noise within 24 px of the discs: all the detector reads, at simulator speed

cell:
  fTc: [0, 0, 120, 0, 0, 0]   # ^F T_C: the PSVS 120 mm out along the flange axis, looking along it

servo:
  law: pbvs
  dz_mm: 600
  gain_per_s: 1.5
  max_linear_mm_s: 100
  max_angular_deg_s: 60
  on_loss: stop

robot:
  period_s: 0.028
  base: [0, 0, 300, 0, 0, 0]   # ^W T_B: W on the robot base, 300 mm below the shoulder (frame B)

world:
  path: trapezium
  b1_mm: 451
  b2_mm: 361
  h_mm: 45
  origin_mm: [-40, 1378, 448]
  orientation_deg: [0, 0, -90]
  speed_mm_s: 15
  accel_mm_s2: 40
  start_delay_s: 2

run:
  experiment: trapezium
  record_every: 10
  initial_offset: [15, -10, 25, 2, -3, 4]
