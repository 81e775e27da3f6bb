"""Camera perception: CNNs mapping a camera frame to the paper's indicators (or DeepDriving's 14).

- targets     label names, output slots, normalisation, the masked weighted MAE loss
- models      AlexNet+, GoogLeNet, GoogLeNet+, compact (registry: build_model)
- dataset     DatasetWriter (collection) and FrameDataset (memory-mapped training reader)
- train       train(TrainConfig, data_dir, out_dir): the paper's two-step recipe, resumable
- evaluate    evaluate(checkpoint, data_dir, out_dir): sMAE (Table 1); Predictor for the loop
- checkpoint  save_checkpoint / load_checkpoint

The package itself imports nothing: import the modules (`from cosim.perception.train import
train`), so the oracle perception path never loads torch.
"""

from __future__ import annotations
