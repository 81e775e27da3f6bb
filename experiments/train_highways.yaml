# Of the previous lineage (models/README.md, History 10): "shipped" below means in its time.
# The any-highway five-indicator CNN, round 0: the shipped architecture (compact, patch4 stem,
# widths 16-32-48-64-64) from scratch on round 0's ground-truth-driver data
# (collect_highways.yaml, two parts), the shipped model's recipe.
#   cosim train experiments/train_highways.yaml --out runs/train_hw0
data: [data/hw0a, data/hw0b]
model: compact
model_kwargs: {widths: [16, 32, 48, 64, 64], stem: patch4}
indicator_set: paper5
lr_step_iters: 2500
iters_scratch: 36000
iters_finetune: 4000
val_fraction: 0.03
val_every_iters: 4000
checkpoint_every_iters: 1000
num_threads: 1
