# Of the previous lineage (models/README.md, History 10): "shipped" below means in its time.
# A five-indicator candidate, round 6 (DAgger, traffic alongside; tried, not shipped:
# models/README.md, History 9): round 5's model (the shipped compact.pt,
# train_highways_r5y.yaml) trained on for 10k iterations in one step on rounds 0, 2, 3, 4, 5
# and 6 (round 6: collect_highways_dagger6.yaml, round 5's CNN driving).
#   cosim train experiments/train_highways_r6.yaml --out runs/train_hw6
data: [data/hw0a, data/hw0b, data/hw2a, data/hw2b, data/hw3a, data/hw3b, data/hw4a, data/hw4b, data/hw5a, data/hw5b, data/hw6a, data/hw6b]
model: compact
model_kwargs: {widths: [16, 32, 48, 64, 64], stem: patch4}
indicator_set: paper5
init_from: runs/train_hw5y/model.pt
lr: 5.0e-4
lr_gamma: 0.85
lr_step_iters: 2000
iters_scratch: 10000
iters_finetune: 0
val_fraction: 0.03
val_every_iters: 2000
checkpoint_every_iters: 1000
num_threads: 1
