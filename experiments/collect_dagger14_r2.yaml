# Tried, not shipped (models/README.md, History 13): the fourteen-indicator CNN's DAgger round 2.
# Training data for the fourteen-indicator CNN, its DAgger round 2: round 1's fourteen-indicator
# CNN (train_dagger14_r1.yaml) drives the Host through the DeepDriving baseline on all training
# networks, in the five-indicator round 3's first two scenarios (collect_dagger_r3.yaml: dense
# traffic with small steering pulses; crowded traffic with two Agents' views, cars alongside
# and just ahead in a neighbour lane), where round 1's baseline lost its laps and had its
# contacts. Every frame is labelled with the truth. Trains round 2
# (train_dagger14_r2.yaml). 90,413 frames, 2.2 min on one core.
#   cosim collect experiments/collect_dagger14_r2.yaml --out data/dg14_2
tracks: [chicanes, esses, hairpins, kidney, oval, right_angles, sweepers,
         oval_2lane, oval_4lane, esses_2lane, esses_4lane,
         "data/nets/train/*.net.xml", "data/nets/train2/*.net.xml"]
frame_every: 2
seed: 710
scenarios:
  dense:
    runs_per_track: 1
    duration_s: 30
    agents: 35
    behaviours: {normal: 0.5, aggressive: 0.2, slow: 0.15, zigzag: 0.15}
    driver: deepdriving
    checkpoint: runs/hw14_r1/model.pt
    perturb: {every_s: 6, duration_s: 0.6, steer: 0.12}
  crowded:
    runs_per_track: 1
    duration_s: 24
    agents: 45
    behaviours: {normal: 0.45, aggressive: 0.15, slow: 0.25, zigzag: 0.15}
    driver: deepdriving
    checkpoint: runs/hw14_r1/model.pt
    perturb: {every_s: 6, duration_s: 0.6, steer: 0.12}
    agent_views: 2
