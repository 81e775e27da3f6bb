# The main job: the paper's A1-A8 controller driving on the shipped compact CNN's five
# indicators, one lap of the unseen test track among 20 Agents; writes camera.mp4 and run.png.
#   cosim run experiments/quickstart.yaml --out runs/quickstart
network: test
laps: 1
agents:
  count: 20
controller:
  kind: a1a8
perception:
  kind: cnn
  checkpoint: models/compact.pt
output:
  video: true
  plot: true
