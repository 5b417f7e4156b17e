# humanpt calibrate-tip on the simulator, as it runs live on a robot: a single light mark on the
# point P' is shown for 2 s (measured by eq. 10-11), then the operator holds the driver tip on P' and
# tilts the TOB through 30 tilts on cones of 10 and 5 deg, pausing 1.5 s at each. Every pause becomes
# one calibration pose; the pivot least squares (and eq. 12-13 with the measured P') recover ^G t_P.
# Output: <out>/tob_tip.yaml (tip: [x, y, z]) for the tob section of a run config, poses.csv, states.csv.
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

run:
  record_every: 10
  settle_s: 0.5
  max_duration_s: 300

world:
  path: pivot
  tip_mm: [3, -4, 60]          # the simulated TOB's real tip: what the calibration must find
  pivot_mm: [150, 1378, 448]   # P'
  orientation_deg: [0, 0, -90] # middle tilt: the light face towards the robot
  spread_deg: 10               # cone half angle
  stations: 30
  hold_s: 1.5
  move_s: 2.0
  marker_s: 2.0
  start_delay_s: 1.0

calibration:
  poses: 30
  method: pivot                # or paper (eq. 12-13 with P' from the mark)
  min_cycles: 10               # a pause must last 10 cycles (0.28 s)
  steady_deg: 0.5
  steady_mm: 1.0
  min_separation_deg: 1.5      # the 5 deg cone's neighbours are 2.1 deg apart
  min_rotation_spread_deg: 10
  max_condition_number: 100
  out: ../results/calibrate_tip
