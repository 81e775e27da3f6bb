# The test set: about 3,000 frames on the unseen test track, evaluation look (no randomisation).
#   cosim collect experiments/collect_test.yaml --out data/test
tracks: [test]
randomise: false
frame_every: 3
seed: 1000
scenarios:
  zigzag: {runs_per_track: 1, duration_s: 100, wander_m: 1.5, lane_hop_period_s: 8}
  follow:
    runs_per_track: 1
    duration_s: 100
    agents: 1
    behaviours: {leader: 1}
    lead_gap_m: 12
    wander_m: 0.6
    lane_change: false
    headway_s: 0.6
  traffic:
    runs_per_track: 1
    duration_s: 100
    agents: 20
    behaviours: {normal: 0.5, aggressive: 0.2, slow: 0.15, zigzag: 0.15}
