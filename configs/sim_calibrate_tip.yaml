# humanpt calibrate-tip in simulation: the operator holds the driver tip on a fixed point and tilts
# the TOB about it (30 tilts on cones of 10 and 5 deg); the pivot least squares recovers ^G t_P. Output:
# <out>/tob_tip.yaml (tip: [x, y, z]) to copy into tob.tip of a run config.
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

detector:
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

run:
  record_every: 10
  settle_s: 0.5

calibration:
  poses: 30
  pivot_mm: [150, 1378, 448]
  orientation_deg: [0, 0, -90]
  spread_deg: 10               # cone half angle; 15 deg puts the camera out of the arm's reach here
  true_tip_mm: [3, -4, 60]     # the simulated TOB's real tip, used only to print the error
  samples_per_pose: 3
  min_rotation_spread_deg: 10
  max_condition_number: 100
  out: ../results/calibrate_tip
