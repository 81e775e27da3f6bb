# Of the previous lineage (models/README.md, History 10): "shipped" below means in its time.
# Training data for the fourteen-indicator CNN, its first on-policy round (DAgger): the shipped
# compact14.pt drives the Host through the DeepDriving baseline on the training networks, with
# steering pulses as in the five-indicator rounds 1-3; every frame is labelled with the truth.
# Trains compact14's round (train_highways14_r1.yaml).
#   cosim collect experiments/collect_highways14_dagger.yaml --out data/hw14r1a --part 1/2 &
#   cosim collect experiments/collect_highways14_dagger.yaml --out data/hw14r1b --part 2/2
tracks: [chicanes, esses, hairpins, kidney, oval, right_angles, sweepers,
         oval_2lane, oval_4lane, esses_2lane, esses_4lane,
         "data/nets/train/*.net.xml", "data/nets/train2/*.net.xml"]
frame_every: 2
seed: 600
scenarios:
  dense:
    runs_per_track: 1
    duration_s: 60
    agents: 35
    behaviours: {normal: 0.5, aggressive: 0.2, slow: 0.15, zigzag: 0.15}
    driver: deepdriving
    checkpoint: models/compact14.pt
    perturb: {every_s: 6, duration_s: 0.6, steer: 0.12}
  sparse:
    runs_per_track: 1
    duration_s: 45
    agents: 10
    behaviours: {normal: 0.4, slow: 0.4, zigzag: 0.2}
    driver: deepdriving
    checkpoint: models/compact14.pt
    perturb: {every_s: 4, duration_s: 0.6, steer: 0.18}
