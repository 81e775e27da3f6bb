name: right_angles
role: train
lanes: 3
lane_width_m: 4.0
speed_limit_kmh: 80
description: >
  L-shaped "city block": six 90-degree corners of radius 80-150 m joined by straights of
  200-1000 m, one of them a right-hand corner (the inside of the L).
# [x_m, y_m, fillet radius_m], counter-clockwise; side 0 (corner 0 -> 1) holds the start.
corners:
  - [0, 0, 100]
  - [1200, 0, 80]
  - [1200, 400, 120]
  - [500, 400, 100]     # right-hand corner
  - [500, 900, 150]
  - [0, 900, 80]
