# The first stage of the shipped CNN (train_compact_v2.yaml is the second): the compact
# network on data/train (experiments/collect_train.yaml without its "follow_side" scenario), the
# paper's five indicators on 14 outputs, two-step training (scratch, then the last FC layers).
#   cosim train experiments/train_compact.yaml --out runs/train_compact
data: data/train
model: compact
model_kwargs: {widths: [24, 32, 48, 64, 64]}  # 0.4 MB; as accurate here as the wider default
indicator_set: paper5
val_fraction: 0.03
val_every_iters: 2000
checkpoint_every_iters: 1000
num_threads: 1
