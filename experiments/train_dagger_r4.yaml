# Tried, not shipped (models/README.md, History 15).
# The any-highway five-indicator CNN, DAgger round 4: round 3's model (train_dagger_r3.yaml)
# trained on for 8k iterations in one step on round 3's data with round 4's in place of
# round 3's second half (collect_dagger_r4.yaml: round 3's CNN driving), lr 2e-4 x 0.75
# every 2k. The data, 17 GB, stays within the page cache of a 23 GB machine.
#   cosim train experiments/train_dagger_r4.yaml --out runs/hw_r4
data: [data/hw0b, data/dg3a, data/dg4a, data/dg4b, data/classic, data/classic2, data/classic_lanes]
model: compact
model_kwargs: {widths: [32, 64, 96, 128, 128], stem: patch4}
indicator_set: paper5
init_from: runs/hw_r3/model.pt
lr: 2.0e-4
lr_gamma: 0.75
lr_step_iters: 2000
iters_scratch: 8000
iters_finetune: 0
val_fraction: 0.03
val_every_iters: 2000
checkpoint_every_iters: 1000
num_threads: 1
