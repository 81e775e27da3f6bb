name: oval
role: train
lanes: 3
lane_width_m: 4.0
speed_limit_kmh: 80
description: >
  Stadium oval: two 1 km straights joined by 180-degree ends of radius 200 m. Long straights,
  gentle constant-radius left bends only (convex).
variants: [2, 4]
# [x_m, y_m, fillet radius_m], counter-clockwise; side 0 (corner 0 -> 1) holds the start.
corners:
  - [0, 0, 200]
  - [1400, 0, 200]
  - [1400, 400, 200]
  - [0, 400, 200]
