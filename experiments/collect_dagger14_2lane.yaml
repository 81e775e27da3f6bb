# Tried, not shipped (models/README.md, History 14): more of the fourteen-indicator CNN's own
# driving on two-lane roads, where the DeepDriving baseline loses its laps (test_2lane). Round
# 1's fourteen-indicator CNN (train_dagger14_r1.yaml, the shipped compact14.pt) drives the
# baseline on the 2-lane training tracks and the generated training networks with a two-lane
# stretch, 18 and 30 Agents, steering pulses; 34,512 frames, 28 s on two parts.
#   cosim collect experiments/collect_dagger14_2lane.yaml --out data/dg14_2l --part 1/2 &
#   cosim collect experiments/collect_dagger14_2lane.yaml --out data/dg14_2l_b --part 2/2
tracks: [oval_2lane, esses_2lane,
         data/nets/train/train_00013.net.xml, data/nets/train2/train_00029.net.xml,
         data/nets/train2/train_00038.net.xml, data/nets/train2/train_00045.net.xml,
         data/nets/train/train_00000.net.xml, data/nets/train/train_00022.net.xml,
         data/nets/train/train_00023.net.xml, data/nets/train2/train_00030.net.xml]
frame_every: 2
seed: 720
scenarios:
  dense:
    runs_per_track: 3
    duration_s: 40
    agents: 30
    behaviours: {normal: 0.5, aggressive: 0.2, slow: 0.15, zigzag: 0.15}
    driver: deepdriving
    checkpoint: runs/hw14_r1/model.pt
    perturb: {every_s: 6, duration_s: 0.6, steer: 0.12}
  medium:
    runs_per_track: 3
    duration_s: 40
    agents: 18
    behaviours: {normal: 0.4, slow: 0.4, zigzag: 0.2}
    driver: deepdriving
    checkpoint: runs/hw14_r1/model.pt
    perturb: {every_s: 5, duration_s: 0.6, steer: 0.15}
