# Table 3 of the paper: dynamic MAE, the CNN's error while it drives (its estimates lag the
# 30 Hz images: the CNN runs at 15 Hz), one lap of the test track among 20 Agents.
# AlexNet+5 drives A1-A8; AlexNet+14 drives the DeepDriving baseline, whose dist_LL/MM/RR stand
# as D1/D2/D3 (to_middle has no fourteen-indicator counterpart). Paper (rad, m):
#   AlexNet+5   Angle 0.043  toMiddle 0.397  D1 8.315  D2 9.233  D3 10.198
#   AlexNet+14  Angle 0.035  distLL 7.970  distMM 6.188  distRR 8.540
#   cosim sweep experiments/table3_dmae.yaml --out runs/table3
description: Table 3, dMAE of AlexNet+5 (A1-A8) and AlexNet+14 (DeepDriving) on the test track
base: quickstart.yaml
set:
  network: test
  laps: 1
  agents.count: 20
  host.max_speed_kmh: 74
  perception.kind: cnn
  perception.rate_hz: 15
  output: {video: false, plot: true}
grid:
  controller.kind:
    a1a8: {perception.checkpoint: models/alexnet_plus.pt}
    deepdriving: {perception.checkpoint: models/alexnet_plus14.pt}
  seed: [0, 1, 2]
