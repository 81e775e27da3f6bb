# Stage 1 of the DeepDriving baseline's perception (stage 2: train_compact14_v2.yaml): the
# compact network on all fourteen indicators (the paper's "AlexNet+14"), same data and recipe
# as train_compact.yaml.
#   cosim train experiments/train_compact14.yaml --out runs/train_compact14
data: data/train
model: compact
model_kwargs: {widths: [24, 32, 48, 64, 64]}
indicator_set: deepdriving14
val_fraction: 0.03
val_every_iters: 2000
checkpoint_every_iters: 1000
num_threads: 1
