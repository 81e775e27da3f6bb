name: sweepers
role: train
lanes: 3
lane_width_m: 4.0
speed_limit_kmh: 80
description: >
  Fast flowing loop of large-radius bends (300-500 m) in both directions, including a long
  right-hand sweeper, with few and short straights.
# [x_m, y_m, fillet radius_m], counter-clockwise; side 0 (corner 0 -> 1) holds the start.
corners:
  - [0, 0, 400]
  - [900, -150, 500]
  - [1600, 250, 400]
  - [1450, 950, 350]
  - [850, 750, 500]     # right
  - [300, 1050, 400]
  - [-300, 600, 300]
