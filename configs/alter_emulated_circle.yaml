# Experiment 2 of the paper (the circle) with the robot behind the ALTER serial protocol: the host talks to
# puma_alter:puma762_alter, which spawns build/bin/alter_emulator on a pseudo-terminal; the emulator moves
# the ODE arm of the `robot:` section by the per-cycle corrections it receives (docs/alter.md).
# Everything else is configs/sim_circle.yaml, so the two error tables can be compared.
# Experiment 2 of the paper in simulation: the TOB on a 246 mm arc, dz = 600 mm, recorded every 10 cycles.
# Geometry (docs/experiments.md): the arc is horizontal, centre (147.5, 1378.5, 448.0) mm in W, base angle
# 50 -> -50 deg; the TOB keeps its orientation and faces the robot (light face along -y), so the camera
# works 600 mm in front of it, well inside the PUMA's reach.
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
  alter:                       # the host's side; the emulator ignores this block
    emulator: true             # spawn alter_emulator on a pty (false: open `device`)
    device: /dev/ttyS0         # used when emulator is false
    baud: 38400                # the paper's rate, 8N1
    frame: tool                # corrections in the tool (flange) frame; or world
    cumulative: false
    report_timeout_ms: 200     # wall deadline for the next report after an answer
    dead_link_cycles: 10       # missing reports in a row before Fault
    emulator_args: ["--time-scale", "0"]   # as fast as the host answers; 1 = the real 28 ms cycle

world:
  path: circle
  centre_mm: [147.5, 1378.5, 448.0]
  radius_mm: 246
  start_deg: 50
  end_deg: -50
  orientation_deg: [0, 0, -90]
  speed_mm_s: 15
  accel_mm_s2: 40
  start_delay_s: 2

run:
  experiment: circle
  record_every: 10
  initial_offset: [15, -10, 25, 2, -3, 4]
