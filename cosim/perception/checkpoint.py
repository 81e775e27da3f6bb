"""Checkpoints: one torch file with the weights and everything needed to use them again.

Layout (a dict saved with torch.save, loadable with weights_only=True):
    format            "cosim-perception-checkpoint"
    version           CHECKPOINT_VERSION
    model_state       state_dict
    meta              plain data: model (registry name), model_kwargs, indicator_set,
                      input_size [H, W], channel_order "BGR", mean / std (per channel, on the
                      0..1 pixel scale, in channel order), manifest (the dataset's, copied),
                      iterations {phase: count}, train_config, smae (when evaluated),
                      torch_version
    optimizer_state   optional, for resuming
    train_state       optional, for resuming (iteration, phase, RNG states)

Writes are atomic (temporary file in the same folder, then rename), so a reader never sees a
half-written checkpoint. Every failure to read becomes a one-line ValueError naming the path.
"""

from __future__ import annotations

import json
import os
import re
import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import torch
from torch import nn

from cosim.atomic import atomic_write
from cosim.perception.models import build_model

CHECKPOINT_FORMAT = "cosim-perception-checkpoint"
CHECKPOINT_VERSION = 1
REQUIRED_META = ("model", "model_kwargs", "indicator_set", "input_size", "mean", "std")


def save_checkpoint(
    path: str | os.PathLike[str],
    model: nn.Module,
    meta: Mapping[str, Any],
    optimizer_state: Mapping[str, Any] | None = None,
    train_state: Mapping[str, Any] | None = None,
) -> Path:
    """Atomically write a checkpoint; `meta` must hold REQUIRED_META and only plain data."""
    path = Path(path)
    missing = [k for k in REQUIRED_META if k not in meta]
    if missing:
        raise ValueError(f"{path}: checkpoint meta lacks {', '.join(missing)}")
    try:  # plain JSON data only, so that torch.load(weights_only=True) reads it back
        plain = json.loads(json.dumps(dict(meta)))
    except (TypeError, ValueError) as e:
        raise ValueError(f"{path}: checkpoint meta is not plain data ({e})") from None
    plain.setdefault("channel_order", "BGR")
    plain["torch_version"] = str(torch.__version__)
    payload: dict[str, Any] = {
        "format": CHECKPOINT_FORMAT,
        "version": CHECKPOINT_VERSION,
        "model_state": model.state_dict(),
        "meta": plain,
    }
    if optimizer_state is not None:
        payload["optimizer_state"] = optimizer_state
    if train_state is not None:
        payload["train_state"] = train_state
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(path, lambda f: torch.save(payload, f), mode="wb")
    return path


def _reason(e: Exception) -> str:
    """The informative line of a torch.load error, without terminal colour codes."""
    lines = [re.sub(r"\x1b\[[0-9;]*m", "", ln).strip() for ln in str(e).splitlines()]
    lines = [ln for ln in lines if ln]
    detail = [ln for ln in lines if ln.startswith("WeightsUnpickler error")]
    return ((detail or lines or [""])[0])[:160]


def read_checkpoint(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The raw checkpoint dict (weights on the CPU), validated; ValueError if unusable."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: no such checkpoint file")
    try:
        with warnings.catch_warnings():  # garbage files also trigger protocol warnings
            warnings.simplefilter("ignore")
            payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as e:  # torch raises pickle, zip, EOF and runtime errors for bad files
        raise ValueError(
            f"{path}: not a readable checkpoint ({type(e).__name__}: {_reason(e)})"
        ) from None
    if not isinstance(payload, dict) or payload.get("format") != CHECKPOINT_FORMAT:
        raise ValueError(f"{path}: not a cosim perception checkpoint (no {CHECKPOINT_FORMAT!r})")
    if payload.get("version") != CHECKPOINT_VERSION:
        raise ValueError(
            f"{path}: checkpoint version {payload.get('version')!r}, "
            f"this code reads {CHECKPOINT_VERSION}"
        )
    meta = payload.get("meta")
    if not isinstance(meta, dict) or "model_state" not in payload:
        raise ValueError(f"{path}: checkpoint lacks meta or model_state")
    missing = [k for k in REQUIRED_META if k not in meta]
    if missing:
        raise ValueError(f"{path}: checkpoint meta lacks {', '.join(missing)}")
    return payload


def model_from_checkpoint(payload: Mapping[str, Any], path: str | os.PathLike[str]) -> nn.Module:
    """Rebuild the registered model from a read_checkpoint dict and load its weights."""
    meta = payload["meta"]
    kwargs = dict(meta["model_kwargs"])
    if "input_size" in kwargs:
        kwargs["input_size"] = tuple(kwargs["input_size"])
    try:
        model = build_model(meta["model"], **kwargs)
        model.load_state_dict(payload["model_state"])
    except (ValueError, TypeError, RuntimeError) as e:
        first = str(e).strip().splitlines()[0]
        raise ValueError(f"{path}: weights do not fit model {meta['model']!r} ({first})") from None
    return model


def load_checkpoint(path: str | os.PathLike[str]) -> tuple[nn.Module, dict[str, Any]]:
    """(model in eval mode on the CPU, meta) from a checkpoint file."""
    payload = read_checkpoint(path)
    model = model_from_checkpoint(payload, path)
    return model.eval(), payload["meta"]


def update_meta(path: str | os.PathLike[str], **changes: Any) -> None:
    """Rewrite a checkpoint with some meta keys replaced (e.g. smae after evaluation)."""
    payload = read_checkpoint(path)
    model = model_from_checkpoint(payload, path)
    save_checkpoint(
        path,
        model,
        {**payload["meta"], **changes},
        payload.get("optimizer_state"),
        payload.get("train_state"),
    )
