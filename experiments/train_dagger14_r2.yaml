# Tried, not shipped (models/README.md, History 13): the fourteen-indicator round 2.
# The any-highway fourteen-indicator CNN, round 2: round 1's (the shipped compact14.pt)
# model (train_dagger14_r1.yaml) trained on for 10k iterations in one step on half of round 0's
# frames (hw0b), the five-indicator round 3's (collect_dagger_r3.yaml: A1-A8 driving, states
# off the ground-truth driver's path) and its own DAgger rounds 1 and 2 (collect_dagger14.yaml,
# collect_dagger14_r2.yaml), lr 3e-4 x 0.75 every 2k. The data (hw0b and dg3 shared with the
# five-indicator round 3, which trains beside it) stays within a 23 GB page cache.
#   cosim train experiments/train_dagger14_r2.yaml --out runs/hw14_r2
data: [data/hw0b, data/dg3a, data/dg3b, data/dg14a, data/dg14b, data/dg14_2]
model: compact
model_kwargs: {widths: [16, 32, 48, 64, 64], stem: patch4}
indicator_set: deepdriving14
init_from: runs/hw14_r1/model.pt
lr: 3.0e-4
lr_gamma: 0.75
lr_step_iters: 2000
iters_scratch: 10000
iters_finetune: 0
val_fraction: 0.03
val_every_iters: 2000
checkpoint_every_iters: 1000
num_threads: 1
