# Of the previous lineage (models/README.md, History 10): "shipped" below means in its time.
# Training data for driving any highway, round 6 (on-policy, DAgger, traffic alongside; tried):
# round 5's CNN (runs/train_hw5y/model.pt, the shipped compact.pt) drives the Host through
# A1-A8 as in round 5 (collect_highways_dagger5.yaml: 45 Agents, two Agents' views per frame
# time, small pulses), on the car and step of this version. Trained on in
# train_highways_r6.yaml (tried, not shipped: models/README.md, History 9).
#   cosim collect experiments/collect_highways_dagger6.yaml --out data/hw6a --part 1/2 &
#   cosim collect experiments/collect_highways_dagger6.yaml --out data/hw6b --part 2/2
tracks: [chicanes, esses, hairpins, kidney, oval, right_angles, sweepers,
         oval_2lane, oval_4lane, esses_2lane, esses_4lane,
         "data/nets/train/*.net.xml", "data/nets/train2/*.net.xml"]
frame_every: 2
seed: 700
scenarios:
  crowded:
    runs_per_track: 1
    duration_s: 40
    agents: 45
    behaviours: {normal: 0.45, aggressive: 0.15, slow: 0.25, zigzag: 0.15}
    driver: a1a8
    checkpoint: runs/train_hw5y/model.pt
    perturb: {every_s: 6, duration_s: 0.6, steer: 0.12}
    agent_views: 2
