# Of the previous lineage (models/README.md, History 10): "shipped" below means in its time.
# The fourteen-indicator CNN, round 1 (DAgger): the shipped compact14.pt
# (train_highways14.yaml) trained on for 14k iterations in one step on round 0, the
# five-indicator rounds 2-3 (their frames carry all fourteen labels) and its own round
# (collect_highways14_dagger.yaml).
#   cosim train experiments/train_highways14_r1.yaml --out runs/train_hw14r1
data: [data/hw0a, data/hw0b, data/hw2a, data/hw2b, data/hw3a, data/hw3b, data/hw14r1a, data/hw14r1b]
model: compact
model_kwargs: {widths: [16, 32, 48, 64, 64], stem: patch4}
indicator_set: deepdriving14
init_from: runs/train_hw14/model.pt
lr: 5.0e-4
lr_gamma: 0.85
lr_step_iters: 2000
iters_scratch: 14000
iters_finetune: 0
val_fraction: 0.03
val_every_iters: 2000
checkpoint_every_iters: 1000
num_threads: 1
