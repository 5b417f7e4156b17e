# Live hand-eye calibration through the ALTER serial protocol (puma_alter <-> pty <-> alter_emulator <-> ODE
# PUMA 762), otherwise as configs/sim_calibrate_handeye.yaml: the TOB fixed in the cell, the arm moving the
# PSVS through 15 generated stations, the TOB's pose from the PSVS at each. On the real controller: set
# robot.alter.emulator to false and device to the serial port, plugins.image_source to the camera (e.g.
# psvs_camera:camera), drop the world section and cell_calibration.truth, and fix the TOB in the cell.
plugins:
  image_source: sim_world:scene
  feature_detector: tob_detector:seed_cross
  pose_estimator: tob_pose:rigid_fit
  robot: puma_alter:puma762_alter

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
  alter:                       # the host's side (docs/alter.md)
    emulator: true
    baud: 38400
    frame: tool
    cumulative: false
    report_timeout_ms: 200
    dead_link_cycles: 10
    emulator_args: ["--time-scale", "0"]

world:
  # The paper's position, yaw and pitch; roll - 90 deg so that the TOB faces the robot (with the paper's
  # angles it faces the floor and the camera would have to be 1.4 m from the base: out of reach).
  path: static
  state: [236.132, 1248.772, 85.284, -2.598, -0.883, -94.535]

run:
  experiment: none

cell_calibration:
  stations:
    count: 15             # calibrate-cell; check-cell takes check_stations
    dz_mm: 600            # the PSVS's working distance
    depth_spread_mm: 80   # dz from 520 to 680 mm
    tilt_deg: 20          # viewing direction tilted up to 20 deg about the TOB, in every direction
    spin_deg: 25          # and turned up to +-25 deg about the optical axis
    aim_spread_mm: 40     # the TOB seen off the image centre too
  check_stations: 5
  settle_s: 0.3
  frames: 1
  truth:                  # simulator only: the camera mount as built
    fTc: [1.5, -2.0, 121.2, 0.35, -0.4, 0.25]
