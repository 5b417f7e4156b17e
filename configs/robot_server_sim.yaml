# `humanpt robot-server` hosting the simulated PUMA 762 of sim_circle.yaml, on loopback without keys.
# For another machine: bind a non-loopback address and add secret_key_file + allowed_clients
# (humanpt keygen; docs/remote.md), or the server refuses to start.
plugins:
  robot: sim_robot:puma762

robot:
  period_s: 0.028
  base: [0, 0, 300, 0, 0, 0]   # ^W T_B, as in sim_circle.yaml

server:
  bind: tcp://127.0.0.1:5555
  max_linear_mm_s: 100         # every received twist is saturated to these before the robot sees it
  max_angular_deg_s: 60
  watchdog_cycles: 20          # 0.56 s without a command: robot stopped until commanded again
