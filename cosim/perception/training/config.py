"""The training recipe: TrainConfig, the per-model defaults (the paper's solvers) and the schedule.

The learning rate is a pure function of the iteration count (phase_and_lr): step 1 ("scratch")
for iters_scratch iterations, then step 2 ("finetune") for iters_finetune with the schedule
restarted. None in a TrainConfig means "the model's default"; `resolved()` fills them in.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from cosim.perception.models import INPUT_SIZES
from cosim.perception.targets import slots

# The columns of MODEL_DEFAULTS's table, in order.
RECIPE_FIELDS = (
    "optimizer", "lr", "momentum", "lr_gamma", "lr_step_iters", "weight_decay",
    "iters_scratch", "iters_finetune",
)  # fmt: skip


def _recipe(*values: Any) -> dict[str, Any]:
    return dict(zip(RECIPE_FIELDS, values, strict=True))


# Per-model recipe defaults. The paper (V): GoogLeNets SGD bs 32, m 0.9, lr 0.01 ×0.96 every
# 32k iterations, 50k (GoogLeNet) / 100k (GoogLeNet+) from scratch + 20k fine-tuning; AlexNet+
# keeps DeepDriving's solver (×0.9 every 8k, weight decay 5e-4) except m 0.5, one step of 200k.
# Weight decay 2e-4 is BVLC GoogLeNet's. Compact is ours: AdamW, because on our rendered scenes
# it reached in 4k iterations what SGD at lr 0.01 or 0.05 had not reached in 4k; 12k + 2k
# iterations gave the sMAE in the perception report with the validation error still falling.
# fmt: off
MODEL_DEFAULTS: dict[str, dict[str, Any]] = {
    #                        opt      lr    m    gamma  step    decay  scratch  finetune
    "alexnet_plus":   _recipe("sgd",   0.01, 0.5, 0.9,   8_000, 5e-4, 200_000, 0),
    "googlenet":      _recipe("sgd",   0.01, 0.9, 0.96, 32_000, 2e-4,  50_000, 20_000),
    "googlenet_plus": _recipe("sgd",   0.01, 0.9, 0.96, 32_000, 2e-4, 100_000, 20_000),
    "compact":        _recipe("adamw", 2e-3, 0.9, 0.9,   2_000, 1e-4,  30_000, 5_000),
}
# fmt: on
# Fields that may differ when resuming: they steer the run, not the result.
RUN_CONTROL = {
    "device",
    "num_threads",
    "num_workers",
    "log_every_iters",
    "checkpoint_every_iters",
    "val_every_iters",
    "stop_at_iter",
    "progress",
}


@dataclass(frozen=True)
class TrainConfig:
    """Training recipe. None means "the model's default" (MODEL_DEFAULTS, models.INPUT_SIZES)."""

    model: str = "compact"  # registered: alexnet_plus | googlenet | googlenet_plus | compact
    model_kwargs: Mapping[str, Any] = field(default_factory=dict)  # the builder's keyword args
    indicator_set: str = "paper5"  # paper5 | deepdriving14
    input_size: tuple[int, int] | None = None  # (H, W) pixels fed to the net
    batch_size: int = 32  # the paper's bs
    optimizer: str | None = None  # "sgd" (the paper's) | "adamw" (betas 0.9, 0.999)
    lr: float | None = None  # initial learning rate; the paper's 0.01
    lr_gamma: float | None = None  # multiplicative decay ...
    lr_step_iters: int | None = None  # ... applied every this many iterations of a phase
    momentum: float | None = None  # SGD only
    weight_decay: float | None = None  # L2 on weights (not biases / BN), Caffe style
    iters_scratch: int | None = None  # step 1: whole network
    iters_finetune: int | None = None  # step 2: zeroed last FC layers only (0 = one-step)
    aux_loss_weight: float = 0.3  # GoogLeNet auxiliary heads, as in Szegedy et al.
    normalisation: str = "data"  # per-channel mean/std from the data | "fixed" (0.5, 0.25)
    val_fraction: float = 0.0  # share of frames (in blocks of 256) held out for validation
    val_every_iters: int = 1000  # validation MAE (val.csv) this often
    init_from: str | None = None  # checkpoint whose weights replace the random init
    seed: int = 0  # weights, data order, dropout
    device: str = "auto"  # cuda when available, else cpu
    num_threads: int | None = None  # torch intra-op threads; None = torch's default
    num_workers: int = 0  # DataLoader worker processes (0: load in the training process)
    log_every_iters: int = 10  # one loss.csv row (means) per this many iterations
    checkpoint_every_iters: int = 1000  # last.pt this often: what a resume starts from
    stop_at_iter: int | None = None  # stop (resumably) once this many iterations are done
    progress: bool = True  # tqdm bar

    def resolved(self) -> TrainConfig:
        """A copy with every None default filled in for this model."""
        if self.model not in MODEL_DEFAULTS:
            raise ValueError(f"unknown model {self.model!r} (known: {sorted(MODEL_DEFAULTS)})")
        slots(self.indicator_set)  # validates the name
        if self.normalisation not in ("data", "fixed"):
            raise ValueError(f"normalisation must be 'data' or 'fixed', not {self.normalisation!r}")
        if self.optimizer not in (None, "sgd", "adamw"):
            raise ValueError(f"optimizer must be 'sgd' or 'adamw', not {self.optimizer!r}")
        defaults = MODEL_DEFAULTS[self.model]
        filled = {k: v for k, v in defaults.items() if getattr(self, k) is None}
        size = self.input_size or INPUT_SIZES[self.model]
        return dataclasses.replace(self, **filled, input_size=(int(size[0]), int(size[1])))

    @property
    def total_iters(self) -> int:
        return int(self.iters_scratch or 0) + int(self.iters_finetune or 0)


def config_to_dict(config: TrainConfig) -> dict[str, Any]:
    """Plain JSON-compatible data (tuples become lists), for checkpoints and comparisons."""
    return json.loads(json.dumps(dataclasses.asdict(config)))


def phase_and_lr(config: TrainConfig, it: int) -> tuple[str, float]:
    """Phase and learning rate of the step that starts after `it` completed iterations."""
    scratch = it < config.iters_scratch
    k = it if scratch else it - config.iters_scratch
    return ("scratch" if scratch else "finetune"), config.lr * config.lr_gamma ** (
        k // config.lr_step_iters
    )
