# Of History 0 (models/README.md): the compact.pt shipped then, the compact network with a 4×4 stride-4 patch stem (0.23 ms
# a frame on one core against 0.68 ms for the first shipped model's conv5 stem), trained from
# scratch in one run (36k + 4k iterations, ~25 min on one core) on data/train_v2: the paper's
# three scenarios + follow_side on the seven 3-lane training tracks (collect_train.yaml).
#   cosim train experiments/train_compact_p4.yaml --out runs/train_compact_p4
data: data/train_v2
model: compact
model_kwargs: {widths: [16, 32, 48, 64, 64], stem: patch4}
indicator_set: paper5
lr_step_iters: 2500   # 2e-3 × 0.9 every 2,500: at 36k it is 4.6e-4, where stage 1's had decayed to
iters_scratch: 36000
iters_finetune: 4000
val_fraction: 0.03
val_every_iters: 2000
checkpoint_every_iters: 1000
num_threads: 1
