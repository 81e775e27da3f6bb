name: kidney
role: train
lanes: 3
lane_width_m: 4.0
speed_limit_kmh: 80
description: >
  Short bean-shaped loop of wide left bends (radius 150-190 m, one of 127 degrees) with a long
  right-hand bend of radius 225 m in its concave side; short straights only.
# [x_m, y_m, fillet radius_m], counter-clockwise; side 0 (corner 0 -> 1) holds the start.
corners:
  - [0, 0, 150]
  - [900, 0, 190]
  - [1050, 450, 150]
  - [600, 300, 225]     # right
  - [150, 525, 150]
