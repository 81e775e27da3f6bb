# Of the previous lineage (models/README.md, History 10): "shipped" below means in its time.
# Training data for driving any highway, round 5 (on-policy, DAgger, traffic alongside): round
# 2's CNN (runs/train_hw2/model.pt, compact.pt before round 5; data/hw5 was collected with that
# file as models/compact.pt, the same bytes) drives the Host through A1-A8 on the training
# networks in dense traffic, and two Agents' cameras add their views of the same instant
# (agent_views), so that the data holds the frames with a car alongside or just ahead in a
# neighbour lane, where `cosim eval`'s traffic split puts most of the static error (0.4-17 %
# of the frames of rounds 0-3; here 22-23 %). Small steering pulses as in round 3. Every frame
# is labelled with the truth.
#   cosim collect experiments/collect_highways_dagger5.yaml --out data/hw5a --part 1/2 &
#   cosim collect experiments/collect_highways_dagger5.yaml --out data/hw5b --part 2/2
tracks: [chicanes, esses, hairpins, kidney, oval, right_angles, sweepers,
         oval_2lane, oval_4lane, esses_2lane, esses_4lane,
         "data/nets/train/*.net.xml", "data/nets/train2/*.net.xml"]
frame_every: 2
seed: 600
scenarios:
  crowded:
    runs_per_track: 1
    duration_s: 40
    agents: 45
    behaviours: {normal: 0.45, aggressive: 0.15, slow: 0.25, zigzag: 0.15}
    driver: a1a8
    checkpoint: runs/train_hw2/model.pt
    perturb: {every_s: 6, duration_s: 0.6, steer: 0.12}
    agent_views: 2
