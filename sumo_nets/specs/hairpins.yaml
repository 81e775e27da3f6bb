name: hairpins
role: train
lanes: 3
lane_width_m: 4.0
speed_limit_kmh: 80
description: >
  Paperclip with a U cut into its top: tight 90-degree left bends of radius 80 m, a 180-degree
  right-hand hairpin of radius 80 m at the bottom of the U, a wide 180-degree left end of
  radius 250 m and a 1.4 km back straight.
# [x_m, y_m, fillet radius_m], counter-clockwise; side 0 (corner 0 -> 1) holds the start.
corners:
  - [0, 0, 100]
  - [1400, 0, 250]
  - [1400, 500, 250]
  - [1000, 500, 80]
  - [1000, 200, 80]     # right-hand hairpin: this corner and the next
  - [840, 200, 80]
  - [840, 500, 80]
  - [0, 500, 100]
