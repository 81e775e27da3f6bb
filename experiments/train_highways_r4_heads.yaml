# Of the previous lineage (models/README.md, History 10): "shipped" below means in its time.
# Step 2 of round 4 again (train_highways_r4.yaml): the last layers zeroed and trained for 2k
# iterations at lr 5e-4 on round 4's trunk.
#   cosim train experiments/train_highways_r4_heads.yaml --out runs/train_hw4h
data: [data/hw0a, data/hw0b, data/hw2a, data/hw2b, data/hw3a, data/hw3b, data/hw4a, data/hw4b]
model: compact
model_kwargs: {widths: [16, 32, 48, 64, 64], stem: patch4}
indicator_set: paper5_edges
init_from: runs/train_hw4_ft3e4/model.pt
lr: 5.0e-4
lr_gamma: 0.85
lr_step_iters: 2000
iters_scratch: 0
iters_finetune: 2000
val_fraction: 0.03
val_every_iters: 1000
checkpoint_every_iters: 1000
num_threads: 1
