# Of the previous lineage (models/README.md, History 10): "shipped" below means in its time.
# A five-indicator candidate, round 5 (DAgger, traffic alongside): the shipped compact.pt
# (round 2, train_highways_r2.yaml) trained on for 14k iterations in one step on rounds 0, 2, 3
# and 5 (round 5: dense traffic with Agents' views, collect_highways_dagger5.yaml).
#   cosim train experiments/train_highways_r5.yaml --out runs/train_hw5
data: [data/hw0a, data/hw0b, data/hw2a, data/hw2b, data/hw3a, data/hw3b, data/hw5a, data/hw5b]
model: compact
model_kwargs: {widths: [16, 32, 48, 64, 64], stem: patch4}
indicator_set: paper5
init_from: runs/train_hw2/model.pt
lr: 5.0e-4
lr_gamma: 0.85
lr_step_iters: 2000
iters_scratch: 14000
iters_finetune: 0
val_fraction: 0.03
val_every_iters: 2000
checkpoint_every_iters: 1000
num_threads: 1
