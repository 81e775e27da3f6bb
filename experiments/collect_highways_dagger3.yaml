# Of the previous lineage (models/README.md, History 10): "shipped" below means in its time.
# Training data for driving any highway, round 3 (on-policy, DAgger): round 2's CNN (the
# shipped compact.pt) drives the Host through A1-A8 on round 2's training networks, with
# steering pulses; every frame is labelled with the truth. Round 3 trains on rounds 0-3
# (train_highways_r3.yaml).
#   cosim collect experiments/collect_highways_dagger3.yaml --out data/hw3a --part 1/2 &
#   cosim collect experiments/collect_highways_dagger3.yaml --out data/hw3b --part 2/2
tracks: [chicanes, esses, hairpins, kidney, oval, right_angles, sweepers,
         oval_2lane, oval_4lane, esses_2lane, esses_4lane,
         "data/nets/train/*.net.xml", "data/nets/train2/*.net.xml"]
frame_every: 2
seed: 400
scenarios:
  dense:
    runs_per_track: 1
    duration_s: 60
    agents: 35
    behaviours: {normal: 0.5, aggressive: 0.2, slow: 0.15, zigzag: 0.15}
    driver: a1a8
    checkpoint: runs/train_hw2/model.pt
    perturb: {every_s: 6, duration_s: 0.6, steer: 0.12}
  sparse:
    runs_per_track: 1
    duration_s: 45
    agents: 10
    behaviours: {normal: 0.4, slow: 0.4, zigzag: 0.2}
    driver: a1a8
    checkpoint: runs/train_hw2/model.pt
    perturb: {every_s: 4, duration_s: 0.6, steer: 0.18}
