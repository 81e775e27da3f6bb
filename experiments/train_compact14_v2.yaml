# Of History 0 (models/README.md): the compact14.pt shipped then, stage 2 of 2: runs/train_compact14 (stage 1:
# train_compact14.yaml) trained on for 5k + 1.5k iterations on data/train_v2 = data/train plus
# the follow_side scenario of experiments/collect_train.yaml (close following in the outer
# lanes), collected by resuming a hard-linked copy of data/train:
#   cp -al data/train data/train_v2 && cosim collect experiments/collect_train.yaml --out data/train_v2
#   cosim train experiments/train_compact14_v2.yaml --out runs/train_compact14_v2
data: data/train_v2
model: compact
model_kwargs: {widths: [24, 32, 48, 64, 64]}
indicator_set: deepdriving14
init_from: runs/train_compact14/model.pt
lr: 5.0e-4       # where the first run's schedule had decayed to by 26k iterations
lr_gamma: 0.8
lr_step_iters: 1000
iters_scratch: 5000
iters_finetune: 1500
val_fraction: 0.03
val_every_iters: 1000
checkpoint_every_iters: 500
num_threads: 1
