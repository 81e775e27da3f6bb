# Superseded (kept to reproduce models/README.md's history): stage 1 of the first shipped
# compact.pt, the conv5-stem network (train_compact_v2.yaml is its stage 2), on data/train
# (experiments/collect_train.yaml without its "follow_side" scenario): the paper's five
# indicators on 14 outputs, two-step training (scratch, then the last FC layers).
#   cosim train experiments/train_compact.yaml --out runs/train_compact
data: data/train
model: compact
model_kwargs: {widths: [24, 32, 48, 64, 64]}  # 0.4 MB; as accurate here as the wider default
indicator_set: paper5
val_fraction: 0.03
val_every_iters: 2000
checkpoint_every_iters: 1000
num_threads: 1
