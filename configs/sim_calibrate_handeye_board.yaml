# Live hand-eye calibration on a board in simulation (humanpt calibrate-handeye --config): the paper's square grid
# (7 x 5 squares of 20 mm at 30 mm pitch) fixed in the cell where sim_calibrate_handeye.yaml has the TOB, a plain
# camera on the flange (configs/sim_board_camera.yaml: 800 x 600, a barrel lens), the arm moving it through 15
# generated stations at about 420 mm from the board. Only the camera mount differs from `cell.fTc`
# (cell_calibration.truth.fTc, the same as sim_calibrate_handeye.yaml's): the calibration must find it.
plugins:
  image_source: sim_world:board     # the board rendered through the flange camera (a real cell: psvs_camera:camera)
  robot: sim_robot:puma762

image_source:
  board_pose: [236.132, 1248.772, 85.284, -2.598, -0.883, -94.535]   # the board's centre as built, in W
  blur_sigma_px: 0.8
  noise_sigma: 2.0                  # grey levels

cell:
  fTc: [0, 0, 120, 0, 0, 0]   # ^F T_C nominal: the camera 120 mm out along the flange axis, looking along it

robot:
  period_s: 0.028
  base: [0, 0, 300, 0, 0, 0]

cell_calibration:
  board:
    kind: squares
    cols: 7
    rows: 5
    square_mm: 20
    pitch_mm: 30
    camera: sim_board_camera.yaml   # relative to this file
  # The board's rough pose in W (its centre; z into the board), as measured with a tape: 3 mm and 1 deg off.
  target: [238.0, 1246.0, 87.0, -2.0, -1.5, -95.0]
  stations:
    count: 15
    dz_mm: 420              # the whole board (260 x 200 mm with its margin) fills about 60 % of the image
    depth_spread_mm: 50     # 370 to 470 mm
    tilt_deg: 35            # viewing direction tilted up to 35 deg about the board's centre
    spin_deg: 35            # and turned up to +-35 deg about the optical axis
    aim_spread_mm: 15       # small: every corner stays in the image
  settle_s: 0.3
  frames: 1
  truth:                    # simulator only: the camera mount as built
    fTc: [1.5, -2.0, 121.2, 0.35, -0.4, 0.25]
