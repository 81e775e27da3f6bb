name: esses
role: train
lanes: 3
lane_width_m: 4.0
speed_limit_kmh: 80
description: >
  A snake of reverse curves (S-bends, radius 140 m, 3 m between them) on the south side,
  alternating left and right 90-degree bends, and a 1.3 km straight along the north side.
variants: [2, 4]
# [x_m, y_m, fillet radius_m], counter-clockwise; side 0 (corner 0 -> 1) holds the start.
corners:
  - [0, 0, 150]
  - [400, 0, 140]
  - [600, 200, 140]     # right
  - [800, 0, 140]
  - [1000, 200, 140]    # right
  - [1200, 0, 140]
  - [1600, 0, 150]
  - [1600, 700, 150]
  - [0, 700, 150]
