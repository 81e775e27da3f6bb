"""Camera perception: CNNs mapping a camera frame to the paper's indicators (or DeepDriving's 14).

- targets     label names, output slots, normalisation, the masked weighted MAE loss
- models      AlexNet+, GoogLeNet, GoogLeNet+, compact (registry: build_model)
- dataset     DatasetWriter (collection) and FrameDataset (memory-mapped training reader)
- train       train(TrainConfig, data_dir, out_dir): the paper's two-step recipe, resumable
- evaluate    evaluate(checkpoint, data_dir, out_dir): sMAE (Table 1); Predictor for the loop
- checkpoint  save_checkpoint / load_checkpoint

Importing this package imports torch; the oracle perception path should not import it. The
functions train and evaluate are not re-exported here (they would shadow their modules):
`from cosim.perception.train import train`, `from cosim.perception.evaluate import evaluate`.
"""

from __future__ import annotations

from cosim.perception.checkpoint import load_checkpoint, save_checkpoint
from cosim.perception.dataset import DatasetWriter, FrameDataset, read_labels, read_manifest
from cosim.perception.evaluate import Predictor
from cosim.perception.models import MODELS, build_model
from cosim.perception.targets import (
    DEEPDRIVING14_NAMES,
    INDICATOR_SETS,
    LABEL_NAMES,
    PAPER5_NAMES,
    decode,
    encode,
)
from cosim.perception.train import TrainConfig

__all__ = [
    "DEEPDRIVING14_NAMES",
    "INDICATOR_SETS",
    "LABEL_NAMES",
    "MODELS",
    "PAPER5_NAMES",
    "DatasetWriter",
    "FrameDataset",
    "Predictor",
    "TrainConfig",
    "build_model",
    "decode",
    "encode",
    "load_checkpoint",
    "read_labels",
    "read_manifest",
    "save_checkpoint",
]
