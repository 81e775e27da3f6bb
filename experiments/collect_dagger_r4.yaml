# Tried, not shipped (models/README.md, History 15).
# Training data for driving any highway, DAgger round 4: round 3's five-indicator CNN
# (train_dagger_r3.yaml) drives the Host through A1-A8 on all training networks in round 3's
# three scenarios (collect_dagger_r3.yaml: dense traffic with small steering pulses, crowded
# traffic with two Agents' views, long strong pulses), a new seed. Round 3's misreads were
# beside a car close ahead in the neighbour lane (models/README.md, History 15); these
# scenarios put the Host there under its own driving. Every frame is labelled with the
# truth. Trains round 4 (train_dagger_r4.yaml).
#   cosim collect experiments/collect_dagger_r4.yaml --out data/dg4a --part 1/2 &
#   cosim collect experiments/collect_dagger_r4.yaml --out data/dg4b --part 2/2
tracks: [chicanes, esses, hairpins, kidney, oval, right_angles, sweepers,
         oval_2lane, oval_4lane, esses_2lane, esses_4lane,
         "data/nets/train/*.net.xml", "data/nets/train2/*.net.xml"]
frame_every: 2
seed: 500
scenarios:
  dense:
    runs_per_track: 1
    duration_s: 30
    agents: 35
    behaviours: {normal: 0.5, aggressive: 0.2, slow: 0.15, zigzag: 0.15}
    driver: a1a8
    checkpoint: runs/hw_r3/model.pt
    perturb: {every_s: 6, duration_s: 0.6, steer: 0.12}
  crowded:
    runs_per_track: 1
    duration_s: 24
    agents: 45
    behaviours: {normal: 0.45, aggressive: 0.15, slow: 0.25, zigzag: 0.15}
    driver: a1a8
    checkpoint: runs/hw_r3/model.pt
    perturb: {every_s: 6, duration_s: 0.6, steer: 0.12}
    agent_views: 2
  swerve:
    runs_per_track: 1
    duration_s: 24
    agents: 10
    behaviours: {normal: 0.4, slow: 0.4, zigzag: 0.2}
    driver: a1a8
    checkpoint: runs/hw_r3/model.pt
    perturb: {every_s: 4, duration_s: 1.2, steer: 0.45}
