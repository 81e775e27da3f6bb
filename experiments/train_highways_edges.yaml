# Of the previous lineage (models/README.md, History 10): "shipped" below means in its time.
# A five-indicator candidate (not shipped: models/README.md, History 6): round 2's model
# (train_highways_r2.yaml) trained on for 20k + 3k iterations on rounds 0, 2 and 3 with the
# paper5_edges set, which adds the distances to the
# carriageway's two outer edges: the closed loop takes toMiddle from the nearer edge and the map
# (docs/indicators.md, "toMiddle on wide roads").
#   cosim train experiments/train_highways_edges.yaml --out runs/train_edges
data: [data/hw0a, data/hw0b, data/hw2a, data/hw2b, data/hw3a, data/hw3b]
model: compact
model_kwargs: {widths: [16, 32, 48, 64, 64], stem: patch4}
indicator_set: paper5_edges
init_from: runs/train_hw2/model.pt
lr: 5.0e-4
lr_gamma: 0.85
lr_step_iters: 2000
iters_scratch: 20000
iters_finetune: 3000
val_fraction: 0.03
val_every_iters: 2000
checkpoint_every_iters: 1000
num_threads: 1
