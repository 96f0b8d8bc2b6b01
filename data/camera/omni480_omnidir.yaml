%YAML:1.0
---
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 7.8652785991964180e+01, 0., 2.3950000000000000e+02, 0.,
       7.8652785991964180e+01, 2.3950000000000000e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 4
   dt: d
   data: [ 0., 0., 0., 0. ]
xi: 7.5925660236529668e-01
image_width: 480
image_height: 480
mask_centre_u: 2.3950000000000000e+02
mask_centre_v: 2.3950000000000000e+02
mask_inner_radius: 40.
mask_outer_radius: 235.
