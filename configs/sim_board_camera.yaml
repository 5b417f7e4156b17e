%YAML:1.0
---
# The simulated flange camera of configs/sim_calibrate_handeye_board.yaml (OpenCV FileStorage, as calibrate-camera
# writes it): the 800 x 600 test camera of the calibration tests, fx 820 px, a strong barrel lens (k1 -0.28).
# sim_world:board renders through it and calibrate-handeye uses it: the intrinsics are known exactly.
image_width: 800
image_height: 600
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 820., 0., 403.2, 0., 815., 296.7, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.28, 0.11, 0.0012, -0.0009, -0.02 ]
