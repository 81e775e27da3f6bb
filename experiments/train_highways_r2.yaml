# Of the previous lineage (models/README.md, History 10): "shipped" below means in its time.
# The any-highway five-indicator CNN, round 2 (DAgger): round 1's model trained on for 20k +
# 3k iterations on rounds 0-2 together (collect_highways.yaml, collect_highways_dagger.yaml,
# collect_highways_dagger2.yaml), the learning rate where round 0's schedule ended.
#   cosim train experiments/train_highways_r2.yaml --out runs/train_hw2
data: [data/hw0a, data/hw0b, data/hw1a, data/hw1b, data/hw2a, data/hw2b]
model: compact
model_kwargs: {widths: [16, 32, 48, 64, 64], stem: patch4}
indicator_set: paper5
init_from: runs/train_hw1/model.pt
lr: 5.0e-4
lr_gamma: 0.85
lr_step_iters: 2000
iters_scratch: 20000
iters_finetune: 3000
val_fraction: 0.03
val_every_iters: 2000
checkpoint_every_iters: 1000
num_threads: 1
