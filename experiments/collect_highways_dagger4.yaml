# Of the previous lineage (models/README.md, History 10): "shipped" below means in its time.
# Training data for driving any highway, round 4 (on-policy, DAgger): the edges candidate
# (train_highways_edges.yaml) drives the Host through A1-A8 on the training networks with
# longer, stronger steering pulses than rounds 1-3, so that the data holds the large yaw
# (0.15-0.4 rad) where the candidates' failures began: in round 3 0.2 % of the frames had
# |Angle| > 0.2 rad, here about a fifth. Every frame is labelled with the truth. Round 4 trains
# on rounds 0, 2, 3 and 4 (train_highways_r4.yaml).
#   cosim collect experiments/collect_highways_dagger4.yaml --out data/hw4a --part 1/2 &
#   cosim collect experiments/collect_highways_dagger4.yaml --out data/hw4b --part 2/2
tracks: [chicanes, esses, hairpins, kidney, oval, right_angles, sweepers,
         oval_2lane, oval_4lane, esses_2lane, esses_4lane,
         "data/nets/train/*.net.xml", "data/nets/train2/*.net.xml"]
frame_every: 2
seed: 500
scenarios:
  dense:
    runs_per_track: 1
    duration_s: 60
    agents: 35
    behaviours: {normal: 0.5, aggressive: 0.2, slow: 0.15, zigzag: 0.15}
    driver: a1a8
    checkpoint: runs/train_edges/model.pt
    perturb: {every_s: 5, duration_s: 1.0, steer: 0.3}
  sparse:
    runs_per_track: 1
    duration_s: 45
    agents: 10
    behaviours: {normal: 0.4, slow: 0.4, zigzag: 0.2}
    driver: a1a8
    checkpoint: runs/train_edges/model.pt
    perturb: {every_s: 4, duration_s: 1.2, steer: 0.45}
