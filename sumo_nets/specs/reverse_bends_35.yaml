name: reverse_bends_35
role: external-test
lanes: 3
lane_width_m: 3.5
speed_limit_kmh: 80
description: >
  Foreign-style peanut with narrower 3.5 m lanes: each long side bends inward through
  back-to-back reverse curves (left 40, right 80, left 40 degrees, radius 150 m); 180-degree
  ends of radius 200 m. Used to check that the controller generalises to other lane widths.
# [x_m, y_m, fillet radius_m], counter-clockwise; side 0 (corner 0 -> 1) holds the start.
corners:
  - [0, 0, 200]
  - [500, 0, 150]
  - [638.7, 116.3, 150]  # right
  - [777.3, 0, 150]
  - [1300, 0, 200]
  - [1300, 400, 200]
  - [800, 400, 150]
  - [661.3, 283.7, 150]  # right
  - [522.7, 400, 150]
  - [0, 400, 200]
