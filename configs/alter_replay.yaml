# humanpt replay through the ALTER serial protocol: the corrections go puma_alter <-> pty <->
# alter_emulator <-> ODE PUMA 762 (otherwise as configs/sim_replay.yaml), e.g.
#   ./build/bin/humanpt replay --config configs/alter_replay.yaml results/trapezium/states.csv
# (the recorded tip columns xp_mm..rollp_deg) or a cleaned path (s_mm or t_s, x_mm..roll_deg).
plugins:
  robot: puma_alter:puma762_alter

robot:
  period_s: 0.028
  base: [0, 0, 300, 0, 0, 0]   # ^W T_B, as in the recording configs
  alter:                       # the host's side (docs/alter.md)
    emulator: true
    baud: 38400
    frame: tool
    cumulative: false
    report_timeout_ms: 200
    dead_link_cycles: 10
    emulator_args: ["--time-scale", "0"]

replay:
  # ^F T_T: the torch TCP 300 mm out along the flange axis. The trapezium's tip frame has its z axis
  # along +y_W (away from the robot), so the flange then faces the piece from 300 mm.
  tool_mm: [0, 0, 300, 0, 0, 0]
  speed_mm_s: 15          # the speed of the demonstration; capped at 100 mm/s
  accel_mm_s2: 40
  gain_per_s: 5           # feedback on the flange pose error, on top of the path feedforward
  joint_margin_deg: 5
  min_manipulability: 0.04   # m^3, the sim_robot's own DLS threshold
  out: ../results/replay_alter
