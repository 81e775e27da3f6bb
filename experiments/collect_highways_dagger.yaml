# Of the previous lineage (models/README.md, History 10): "shipped" below means in its time.
# Training data for driving any highway, round 1 (on-policy, DAgger): round 0's CNN drives the
# Host through A1-A8 on the same training networks as collect_highways.yaml, with steering
# pulses now and then, and every frame is labelled with the truth: the states the CNN's own
# errors lead to, which the ground-truth driver never visits. Round 1 trains on rounds 0 and
# 1 together (train_highways_r1.yaml).
#   cosim collect experiments/collect_highways_dagger.yaml --out data/hw1a --part 1/2 &
#   cosim collect experiments/collect_highways_dagger.yaml --out data/hw1b --part 2/2
tracks: [chicanes, esses, hairpins, kidney, oval, right_angles, sweepers,
         oval_2lane, oval_4lane, esses_2lane, esses_4lane, "data/nets/train/*.net.xml"]
frame_every: 2
seed: 200
scenarios:
  dense:
    runs_per_track: 1
    duration_s: 90
    agents: 35
    behaviours: {normal: 0.5, aggressive: 0.2, slow: 0.15, zigzag: 0.15}
    driver: a1a8
    checkpoint: runs/train_hw0/model.pt
    perturb: {every_s: 7, duration_s: 0.6, steer: 0.12}
  sparse:
    runs_per_track: 1
    duration_s: 60
    agents: 10
    behaviours: {normal: 0.4, slow: 0.4, zigzag: 0.2}
    driver: a1a8
    checkpoint: runs/train_hw0/model.pt
    perturb: {every_s: 5, duration_s: 0.6, steer: 0.15}
