# Live hand-eye calibration of the PSVS on a board in simulation (humanpt calibrate-handeye --config): the
# paper's square grid (7 x 5 squares of 20 mm at 30 mm pitch) fixed in the cell, the PSVS on the flange with its
# left light path covered (a cap over that mirror), so that only the right virtual camera sees the board. Its
# model is the psvs section (the lens about the real camera's centre, then the right view's pinhole, its
# optical centre half the baseline beside C's); fTc comes out for C, the PSVS's frame that `run` uses. Only the
# camera mount differs from `cell.fTc` (cell_calibration.truth.fTc, the same as the other hand-eye configs').
plugins:
  image_source: sim_world:board     # the board rendered through the right virtual camera (a real cell: psvs_camera:camera)
  robot: sim_robot:puma762

psvs:                               # the PSVS on the flange (calibrate-psvs's psvs.yaml: psvs: {from: ...})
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
  distortion: [-0.08, 0.05, 0, 0, 0]   # a mild barrel lens (the real camera's, about its centre)

image_source:
  board_pose: [236.132, 1248.772, 85.284, -2.598, -0.883, -94.535]   # the board's centre as built, in W
  blur_sigma_px: 0.8
  noise_sigma: 2.0                  # grey levels

cell:
  fTc: [0, 0, 120, 0, 0, 0]   # ^F T_C nominal: the PSVS 120 mm out along the flange axis, looking along it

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
    camera: psvs_right       # the psvs section's right view (cover the left light path)
  # The board's rough pose in W (its centre; z into the board), as measured with a tape: 3 mm and 1 deg off.
  target: [238.0, 1246.0, 87.0, -2.0, -1.5, -95.0]
  stations:
    count: 15
    dz_mm: 560              # the whole board (260 x 200 mm with its margin) fills about half the image
    depth_spread_mm: 50
    tilt_deg: 35
    spin_deg: 35
    aim_spread_mm: 15
  settle_s: 0.3
  frames: 1
  truth:                    # simulator only: the camera mount as built
    fTc: [1.5, -2.0, 121.2, 0.35, -0.4, 0.25]
