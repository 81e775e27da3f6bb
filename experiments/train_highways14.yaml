# Of the previous lineage (models/README.md, History 10): "shipped" below means in its time.
# The any-highway fourteen-indicator CNN for the DeepDriving baseline: the compact network on
# DeepDriving's fourteen, from scratch on the any-highway data of both rounds (the same frames
# as the five-indicator model's round 1), the five-indicator model's recipe.
#   cosim train experiments/train_highways14.yaml --out runs/train_hw14
data: [data/hw0a, data/hw0b, data/hw1a, data/hw1b]
model: compact
model_kwargs: {widths: [16, 32, 48, 64, 64], stem: patch4}
indicator_set: deepdriving14
lr_step_iters: 2500
iters_scratch: 36000
iters_finetune: 4000
val_fraction: 0.03
val_every_iters: 4000
checkpoint_every_iters: 1000
num_threads: 1
