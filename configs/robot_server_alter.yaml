# `humanpt robot-server` hosting the PUMA through its ALTER port, here the controller emulator (as in
# alter_emulated_circle.yaml), on loopback without keys: the paper's two-PC layout end to end.
# For another machine: bind a non-loopback address and add secret_key_file + allowed_clients
# (humanpt keygen; docs/remote.md), or the server refuses to start.
plugins:
  robot: puma_alter:puma762_alter

robot:
  period_s: 0.028
  base: [0, 0, 300, 0, 0, 0]   # ^W T_B, as in sim_circle.yaml
  alter:
    emulator: true
    baud: 38400
    frame: tool
    cumulative: false
    report_timeout_ms: 200
    dead_link_cycles: 10
    emulator_args: ["--time-scale", "0"]

server:
  bind: tcp://127.0.0.1:5555
  max_linear_mm_s: 100         # every received twist is saturated to these before the robot sees it
  max_angular_deg_s: 60
  watchdog_cycles: 20          # 0.56 s without a command: robot stopped until commanded again
