"""Training: the paper's two-step SGD recipe in one readable loop, resumable from out_dir.

Step 1 ("scratch") trains the whole network from random weights for iters_scratch iterations.
Step 2 ("finetune") sets each head's output FC layer to zero (a sigmoid of zero starts at 0.5),
freezes everything else and trains only those layers for iters_finetune iterations with a fresh
optimizer and the learning-rate schedule restarted (the paper re-runs its solver). The schedule
is a pure function of the iteration count, and the data order is a pure function of (seed,
iteration), so a run resumed from its last checkpoint continues exactly as if never stopped.

out_dir gets: last.pt (periodic, with optimizer state), model.pt (final, weights + meta),
loss.csv (one row per log_every_iters iterations: the means over those iterations), val.csv
(when val_fraction > 0) and loss.png (plot_losses). The recipe and its schedule are
cosim.perception.train_config, the logs cosim.perception.train_log; their names are importable
from here as well.
"""

from __future__ import annotations

import os
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn
from torch.utils.data import DataLoader
from tqdm import tqdm

from cosim.perception.checkpoint import (
    model_from_checkpoint,
    read_checkpoint,
    save_checkpoint,
)
from cosim.perception.dataset import (
    FrameDataset,
    IterationBatches,
    channel_stats,
    split_indices,
)
from cosim.perception.dataset_store import read_manifest
from cosim.perception.evaluate import run_model, smae
from cosim.perception.models import (
    build_model,
    builder_kwargs,
    last_fc_layers,
    takes_input_size,
)
from cosim.perception.targets import masked_weighted_mae, per_slot_mae, slots
from cosim.perception.train_config import (
    MODEL_DEFAULTS,
    RUN_CONTROL,
    TrainConfig,
    config_to_dict,
    phase_and_lr,
)
from cosim.perception.train_log import LossLog, _append_row, _truncate_rows, plot_losses


def freeze_for_finetune(model: nn.Module, *, zero: bool) -> list[nn.Parameter]:
    """Freeze all but the last FC layers (zeroing them first if asked); their parameters."""
    for p in model.parameters():
        p.requires_grad_(False)
    trainable = []
    for layer in last_fc_layers(model):
        for p in layer.parameters():
            if zero:
                nn.init.zeros_(p)
            p.requires_grad_(True)
            trainable.append(p)
    return trainable


def make_optimizer(model: nn.Module, config: TrainConfig) -> torch.optim.Optimizer:
    """SGD or AdamW over the trainable parameters; no weight decay on biases and BN (Caffe's
    AlexNet/GoogLeNet solvers also exempt biases)."""
    params = [p for p in model.parameters() if p.requires_grad]
    groups = [
        {"params": [p for p in params if p.ndim >= 2], "weight_decay": config.weight_decay},
        {"params": [p for p in params if p.ndim < 2], "weight_decay": 0.0},
    ]
    if config.optimizer == "sgd":
        return torch.optim.SGD(groups, lr=config.lr, momentum=config.momentum)
    return torch.optim.AdamW(groups, lr=config.lr, betas=(0.9, 0.999))


def _set_train_mode(model: nn.Module) -> None:
    model.train()
    # Frozen batch norms keep their running statistics during fine-tuning.
    for m in model.modules():
        if isinstance(m, nn.modules.batchnorm._BatchNorm) and not any(
            p.requires_grad for p in m.parameters()
        ):
            m.eval()


def _check_resumable(
    meta: Mapping[str, Any], config: TrainConfig, manifest: Any, it: int, phase: str
) -> None:
    """Only RUN_CONTROL fields may change, and the phase lengths while the change is still
    in the future (shorten or extend a run before reaching the new boundary)."""
    old, now = meta["train_config"], config_to_dict(config)
    lengths_ok = (
        (phase == "scratch" and it <= config.iters_scratch)
        or (phase == "finetune" and old["iters_scratch"] == config.iters_scratch)
    ) and it <= config.total_iters
    free = RUN_CONTROL | ({"iters_scratch", "iters_finetune"} if lengths_ok else set())
    diff = [
        f"{k}: {old.get(k)!r} -> {v!r}" for k, v in now.items() if k not in free and old.get(k) != v
    ]
    if diff:
        raise ValueError(f"cannot resume with a different config ({'; '.join(diff)})")
    if meta["manifest"] != manifest:
        raise ValueError("cannot resume: the dataset's manifest differs from the checkpoint's")


def train(
    config: TrainConfig, data_dir: str | os.PathLike[str], out_dir: str | os.PathLike[str]
) -> Path:
    """Train (or resume training) into out_dir; returns model.pt, or last.pt if stopped early."""
    cfg = config.resolved()
    data_dir, out_dir = Path(data_dir), Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    last_path, final_path = out_dir / "last.pt", out_dir / "model.pt"
    val_csv = out_dir / "val.csv"
    device = torch.device(
        ("cuda" if torch.cuda.is_available() else "cpu") if cfg.device == "auto" else cfg.device
    )
    if cfg.num_threads:
        torch.set_num_threads(cfg.num_threads)
    manifest = read_manifest(data_dir)
    used = slots(cfg.indicator_set)
    log = LossLog(out_dir / "loss.csv", [s.name for s in used])
    end = cfg.total_iters
    stop = end if cfg.stop_at_iter is None else min(end, cfg.stop_at_iter)
    kwargs = dict(cfg.model_kwargs)
    if takes_input_size(cfg.model):
        kwargs["input_size"] = tuple(cfg.input_size)
    kwargs = builder_kwargs(cfg.model, **kwargs)

    saved: dict[str, Any] | None = None
    if last_path.exists():  # resume exactly where the last checkpoint left off
        saved = read_checkpoint(last_path)
        state = saved["train_state"]
        it, phase, wall_s = state["iteration"], state["phase"], state["wall_s"]
        _check_resumable(saved["meta"], cfg, manifest, it, phase)
        model = model_from_checkpoint(saved, last_path)
        mean, std = saved["meta"]["mean"], saved["meta"]["std"]
        log.restore(state["log_acc"], device)
        torch.set_rng_state(state["rng"]["torch"])
        if device.type == "cuda" and "cuda" in state["rng"]:
            torch.cuda.set_rng_state_all(state["rng"]["cuda"])
        _truncate_rows(log.path, it)
        _truncate_rows(val_csv, it)
    else:
        if cfg.normalisation == "data":
            mean, std = channel_stats(data_dir, seed=cfg.seed)
        else:
            mean, std = [0.5] * 3, [0.25] * 3
        torch.manual_seed(cfg.seed)
        model = build_model(cfg.model, **kwargs)
        if cfg.init_from:
            init = read_checkpoint(cfg.init_from)
            model.load_state_dict(model_from_checkpoint(init, cfg.init_from).state_dict())
        it, phase, wall_s = 0, "scratch", 0.0
        log.path.unlink(missing_ok=True)
        val_csv.unlink(missing_ok=True)
    if phase == "finetune":
        freeze_for_finetune(model, zero=False)
    model.to(device)
    optimizer = make_optimizer(model, cfg)
    if saved is not None:
        optimizer.load_state_dict(saved["optimizer_state"])

    train_idx, val_idx = split_indices(manifest["count"], cfg.val_fraction, seed=cfg.seed)
    common = dict(input_size=cfg.input_size, mean=mean, std=std)
    train_set = FrameDataset(data_dir, cfg.indicator_set, indices=train_idx, **common)
    val_set = None
    if len(val_idx):
        val_set = FrameDataset(data_dir, cfg.indicator_set, indices=val_idx, **common)
    loader = DataLoader(
        train_set,
        batch_sampler=IterationBatches(len(train_set), cfg.batch_size, cfg.seed, it, stop),
        num_workers=cfg.num_workers,
        pin_memory=device.type == "cuda",
    )
    slot_idx = [s.index for s in used]
    weights = np.array([s.weight for s in used])

    def meta(smae_val: Mapping[str, Any] | None = None) -> dict[str, Any]:
        done_scratch = min(it, cfg.iters_scratch)
        old = saved["meta"].get("smae", {}) if saved else {}
        return dict(
            model=cfg.model,
            model_kwargs=kwargs,
            indicator_set=cfg.indicator_set,
            input_size=list(cfg.input_size),
            channel_order=manifest["channel_order"],
            mean=list(mean),
            std=list(std),
            manifest=manifest,
            data_dir=str(data_dir),
            train_config=config_to_dict(cfg),
            iterations={"scratch": done_scratch, "finetune": it - done_scratch},
            smae={**old, **({"val": dict(smae_val)} if smae_val else {})},
        )

    def checkpoint() -> None:
        rng = {"torch": torch.get_rng_state()}
        if device.type == "cuda":
            rng["cuda"] = torch.cuda.get_rng_state_all()
        state = dict(iteration=it, phase=phase, wall_s=wall_s, log_acc=log.state(), rng=rng)
        save_checkpoint(last_path, model, meta(), optimizer.state_dict(), state)

    bar = tqdm(total=end, initial=it, disable=not cfg.progress, desc=f"train {cfg.model}")
    _set_train_mode(model)
    t_last = time.perf_counter()
    for xb, yb in loader:
        step_phase, lr = phase_and_lr(cfg, it)
        if step_phase == "finetune" and phase == "scratch":
            phase = "finetune"
            freeze_for_finetune(model, zero=True)
            optimizer = make_optimizer(model, cfg)
            _set_train_mode(model)
        for group in optimizer.param_groups:
            group["lr"] = lr
        xb, yb = xb.to(device, non_blocking=True), yb.to(device, non_blocking=True)
        out = model(xb)
        heads = out if isinstance(out, tuple) else (out,)
        loss_main = masked_weighted_mae(heads[0], yb, cfg.indicator_set)
        loss = loss_main
        for aux in heads[1:]:
            loss = loss + cfg.aux_loss_weight * masked_weighted_mae(aux, yb, cfg.indicator_set)
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        optimizer.step()
        it += 1

        with torch.no_grad():
            per_slot = per_slot_mae(heads[0].detach(), yb)[slot_idx]
            log.add(torch.cat([loss_main.detach().view(1), loss.detach().view(1), per_slot]))
        now = time.perf_counter()
        wall_s, t_last = wall_s + (now - t_last), now
        if it % cfg.log_every_iters == 0 or it == stop:
            bar.set_postfix(loss=f"{log.write(it, step_phase, lr, wall_s):.4f}", phase=step_phase)
        if val_set is not None and (it % cfg.val_every_iters == 0 or it == end):
            err = np.abs(run_model(model, val_set, 64, device) - val_set.targets)[:, slot_idx]
            row = [it, step_phase, float((err.mean(0) * weights).sum() / weights.sum())]
            _append_row(
                val_csv,
                ["iteration", "phase", "loss", *log.header[4:-2]],
                row + err.mean(0).tolist(),
            )
            _set_train_mode(model)
        if it % cfg.checkpoint_every_iters == 0 or it == stop:
            checkpoint()
        bar.update(1)
    bar.close()

    if log.path.exists():
        plot_losses(log.path, out_dir / "loss.png")
    if it < end:
        return last_path
    if not final_path.exists() or saved is None or saved["train_state"]["iteration"] < end:
        smae_val = None
        if val_set is not None:
            outputs = run_model(model, val_set, 64, device)
            smae_val = smae(outputs, val_set.labels, cfg.indicator_set)
        save_checkpoint(final_path, model.cpu(), meta(smae_val))
    return final_path


__all__ = [
    "MODEL_DEFAULTS",
    "RUN_CONTROL",
    "LossLog",
    "TrainConfig",
    "config_to_dict",
    "freeze_for_finetune",
    "make_optimizer",
    "phase_and_lr",
    "plot_losses",
    "train",
]
