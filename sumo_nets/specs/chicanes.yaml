name: chicanes
role: train
lanes: 3
lane_width_m: 4.0
speed_limit_kmh: 80
description: >
  Two long straights, each broken by a chicane (left-right-right-left, radius 80-100 m, a
  lateral shift of 30-60 m), joined by a wide 180-degree end (radius 160 m) and a square end
  of two 90-degree bends of radius 90 m.
# [x_m, y_m, fillet radius_m], counter-clockwise; side 0 (corner 0 -> 1) holds the start.
corners:
  - [0, 0, 90]
  - [700, 0, 100]
  - [780, 30, 100]      # right
  - [840, 30, 100]      # right
  - [920, 0, 100]
  - [1700, 0, 160]
  - [1700, 320, 160]
  - [1000, 320, 80]
  - [920, 380, 80]      # right
  - [820, 380, 80]      # right
  - [740, 320, 80]
  - [0, 320, 90]
