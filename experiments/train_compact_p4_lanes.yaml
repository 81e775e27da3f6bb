# Tried, not shipped (models/README.md): train_compact_p4.yaml's network and recipe on
# data/train_v3 = data/train_v2 + all four scenarios on oval and esses with 2 and 4 lanes
# (collect_train.yaml with those four tracks added): 244,200 frames.
#   cosim train experiments/train_compact_p4_lanes.yaml --out runs/train_compact_p4_lanes
data: data/train_v3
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
