name: test
role: test
lanes: 3
lane_width_m: 4.0
speed_limit_kmh: 80
description: >
  Unseen test track mixing the training features in a new layout: a 600 m straight, a
  90-degree sweeper (radius 300 m), a right-left S-bend (radius 120 m), a 180-degree left
  hairpin of radius 85 m at the tip of a finger, a 90-degree right-hand bend (radius 150 m), a
  long straight west, a 127-degree left bend (radius 150 m) and a gentle right kink.
variants: [2, 4]
# [x_m, y_m, fillet radius_m], counter-clockwise; side 0 (corner 0 -> 1) holds the start.
corners:
  - [0, 0, 150]
  - [1200, 0, 300]
  - [1200, 450, 120]    # right: S-bend with the next
  - [1338.6, 530, 120]
  - [1338.6, 1000, 85]  # left hairpin: this corner and the next
  - [1168.6, 1000, 85]
  - [1168.6, 750, 150]  # right
  - [300, 750, 100]
  - [300, 400, 200]     # right
