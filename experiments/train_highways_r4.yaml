# Of the previous lineage (models/README.md, History 10): "shipped" below means in its time.
# A five-indicator candidate, round 4 (DAgger; not shipped: models/README.md, History 7): the
# edges candidate (train_highways_edges.yaml) trained on for 14k + 2k iterations on rounds 0,
# 2, 3 and 4 (round 4: collect_highways_dagger4.yaml, the large-yaw round it drove itself).
# At lr 3e-4 the 2k iterations of step 2 (the zeroed last layers) did not bring D1-D3 back
# (sMAE D2 6.4 m on data/test); train_highways_r4_heads.yaml redoes step 2 at 5e-4.
#   cosim train experiments/train_highways_r4.yaml --out runs/train_hw4_ft3e4
#   cosim train experiments/train_highways_r4_heads.yaml --out runs/train_hw4h
data: [data/hw0a, data/hw0b, data/hw2a, data/hw2b, data/hw3a, data/hw3b, data/hw4a, data/hw4b]
model: compact
model_kwargs: {widths: [16, 32, 48, 64, 64], stem: patch4}
indicator_set: paper5_edges
init_from: runs/train_edges/model.pt
lr: 3.0e-4
lr_gamma: 0.85
lr_step_iters: 2000
iters_scratch: 14000
iters_finetune: 2000
val_fraction: 0.03
val_every_iters: 2000
checkpoint_every_iters: 1000
num_threads: 1
