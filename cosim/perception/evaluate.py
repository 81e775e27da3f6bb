"""Evaluation: static MAE (sMAE, the paper's Table 1) over a dataset, and the closed-loop Predictor.

sMAE is reported in physical units (radians, metres) per indicator. For deepdriving14 models the
DeepDriving names are reported too and dist_ll / dist_mm / dist_rr also stand as d1 / d2 / d3
(the paper's Table 3 mapping); to_middle has no deepdriving14 output and is reported as null.
"""

from __future__ import annotations

import json
import os
import time
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn
from torch.utils.data import DataLoader

from cosim.perception.checkpoint import load_checkpoint, update_meta
from cosim.perception.dataset import FrameDataset, Normaliser
from cosim.perception.models import fold_input_normalisation, fuse_for_inference
from cosim.perception.targets import (
    DEEPDRIVING_TO_PAPER,
    DIST_CAP_M,
    DIST_NAMES,
    PAPER5_NAMES,
    decode,
    decode_one,
    indicator_names,
)

# The paper's Table 1 (test-track sMAE; Angle in rad, others in m).
PAPER_TABLE1: dict[str, dict[str, float]] = {
    "AlexNet+": {"angle": 0.034, "to_middle": 0.539, "d1": 6.864, "d2": 7.048, "d3": 8.388},
    "GoogLeNet": {"angle": 0.041, "to_middle": 0.389, "d1": 5.190, "d2": 3.227, "d3": 5.905},
    "GoogLeNet+": {"angle": 0.029, "to_middle": 0.347, "d1": 6.055, "d2": 3.155, "d3": 5.450},
}
ROW_TITLES = {"angle": "Angle", "to_middle": "toMiddle", "d1": "D1", "d2": "D2", "d3": "D3"}


def run_model(
    model: nn.Module,
    dataset: FrameDataset,
    batch_size: int = 64,
    device: torch.device | str = "cpu",
    num_workers: int = 0,
) -> np.ndarray:
    """(N, 14) main-head outputs over a dataset, in eval mode and dataset order."""
    was_training = model.training
    model.eval()
    loader = DataLoader(dataset, batch_size=batch_size, shuffle=False, num_workers=num_workers)
    outs = []
    with torch.inference_mode():
        for xb, _ in loader:
            outs.append(model(xb.to(device)).float().cpu().numpy())
    model.train(was_training)
    return np.concatenate(outs) if outs else np.zeros((0, 14), dtype=np.float32)


def smae(
    outputs: np.ndarray, labels: Mapping[str, np.ndarray], indicator_set: str
) -> dict[str, float | None]:
    """Mean absolute error per indicator in physical units (paper names always present)."""
    pred = decode(outputs, indicator_set)
    result: dict[str, float | None] = {}
    for name, values in pred.items():
        truth = np.asarray(labels[name], dtype=np.float64)
        if name in DIST_NAMES:  # the 75 m cap is part of the label's definition
            truth = np.minimum(truth, DIST_CAP_M)
        result[name] = float(np.mean(np.abs(values - truth))) if len(truth) else None
    for dd, paper in DEEPDRIVING_TO_PAPER.items():
        if dd in result and paper not in result:
            result[paper] = result[dd]
    for name in PAPER5_NAMES:
        result.setdefault(name, None)
    return result


def smae_markdown(
    result: Mapping[str, Any], model_title: str, indicator_set: str = "paper5"
) -> str:
    """A Table 1 style Markdown table: this model beside the paper's three columns; for
    deepdriving14 the other DeepDriving indicators follow (no paper values: "—")."""
    cols = [model_title, *PAPER_TABLE1]
    lines = [
        "Static mean absolute errors (Angle in radians, others in metres).",
        "",
        "| Indicator | " + " | ".join(cols) + " |",
        "|---|" + "---|" * len(cols),
    ]

    def fmt(v: float | None) -> str:
        return "—" if v is None else f"{v:.3f}"

    for name in PAPER5_NAMES:
        paper = [PAPER_TABLE1[c][name] for c in PAPER_TABLE1]
        cells = " | ".join(map(fmt, [result[name], *paper]))
        lines.append(f"| {ROW_TITLES[name]} | {cells} |")
    dashes = " | ".join(["—"] * len(PAPER_TABLE1))
    for name in indicator_names(indicator_set):
        if name not in PAPER5_NAMES:
            lines.append(f"| {name} | {fmt(result[name])} | {dashes} |")
    fps = result.get("frames_per_s")
    if fps:
        lines += ["", f"{result.get('frames', '?')} frames, {fps:.0f} frames/s "
                  f"(batch {result.get('batch_size', '?')}, {result.get('device', '?')})."]
    return "\n".join(lines) + "\n"


def evaluate(
    checkpoint: str | os.PathLike[str],
    data_dir: str | os.PathLike[str],
    out_dir: str | os.PathLike[str],
    *,
    batch_size: int = 64,
    device: str = "auto",
    num_threads: int | None = None,
    record: bool = True,
) -> dict[str, Any]:
    """Write out_dir/smae.json and smae.md for a checkpoint on a dataset; returns the json dict.

    With record=True the result is also stored in the checkpoint's meta under
    smae[<dataset folder name>].
    """
    if num_threads:
        torch.set_num_threads(num_threads)
    dev = torch.device(
        ("cuda" if torch.cuda.is_available() else "cpu") if device == "auto" else device
    )
    model, meta = load_checkpoint(checkpoint)
    dataset = FrameDataset(
        data_dir,
        meta["indicator_set"],
        input_size=meta["input_size"],
        mean=meta["mean"],
        std=meta["std"],
    )
    model = (fuse_for_inference(model) if dev.type == "cpu" else model).to(dev)
    t0 = time.perf_counter()
    outputs = run_model(model, dataset, batch_size=batch_size, device=dev)
    elapsed_s = time.perf_counter() - t0
    result: dict[str, Any] = smae(outputs, dataset.labels, meta["indicator_set"])
    result |= {
        "frames": len(dataset),
        "frames_per_s": len(dataset) / elapsed_s if elapsed_s > 0 else None,
        "batch_size": batch_size,
        "device": str(dev),
        "model": meta["model"],
        "indicator_set": meta["indicator_set"],
        "checkpoint": str(checkpoint),
        "dataset": str(data_dir),
    }
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "smae.json").write_text(json.dumps(result, indent=2) + "\n")
    table = smae_markdown(result, f"{meta['model']} (ours)", meta["indicator_set"])
    (out_dir / "smae.md").write_text(table)
    if record:
        names = [*indicator_names(meta["indicator_set"]), *PAPER5_NAMES]
        entry = {k: result[k] for k in dict.fromkeys(names)} | {"frames": len(dataset)}
        update_meta(checkpoint, smae={**meta.get("smae", {}), Path(data_dir).name: entry})
    return result


def _frozen(model: torch.nn.Module, input_size: tuple[int, int], device) -> torch.nn.Module:
    """The model traced and frozen by TorchScript: the same outputs, ~20 % less time per frame
    at batch 1 on a CPU (Python's per-module call overhead is gone). Falls back to the module.

    On a CPU, TorchScript's oneDNN Graph fuser is switched on (a process-wide flag): after two
    profiling runs it compiles each conv + bias + ReLU chain into one oneDNN kernel. At batch 1
    that halves the shipped compact model's time (200 -> 100 us a frame, measured); outputs
    move by ~1e-7, float rounding."""
    example = torch.zeros(1, 3, *input_size, device=device).to(memory_format=torch.channels_last)
    if torch.device(device).type == "cpu":
        torch.jit.enable_onednn_fusion(True)
    try:
        with torch.inference_mode(False), torch.no_grad(), warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return torch.jit.freeze(torch.jit.trace(model, example))
    except Exception:  # a model TorchScript cannot trace still runs eagerly
        return model


# TorchScript profiles the first runs and optimises (fuses, compiles) the graph on the next.
_WARM_UP_RUNS = 3


class Predictor:
    """A loaded checkpoint for the closed loop: uint8 H×W×3 BGR camera frame(s) → indicators.

    Construction sets torch's intra-op thread count for the whole process (num_threads; at
    batch 1 one thread is fastest and leaves the other core to SUMO and the renderer). The batch-1
    path reuses one pre-allocated input buffer laid out as channels_last, runs a BN-fused copy
    of the model under inference_mode, and returns plain floats.
    """

    def __init__(
        self,
        checkpoint: str | os.PathLike[str],
        *,
        num_threads: int | None = 1,
        device: str = "cpu",
    ) -> None:
        if num_threads:
            torch.set_num_threads(num_threads)
        model, meta = load_checkpoint(checkpoint)
        self.meta = meta
        self.indicator_set: str = meta["indicator_set"]
        self.names = indicator_names(self.indicator_set)
        self.device = torch.device(device)
        self.input_size = tuple(meta["input_size"])
        self.normaliser = Normaliser(self.input_size, meta["mean"], meta["std"])
        model = fuse_for_inference(model)
        self._scale = torch.from_numpy(self.normaliser.scale)
        self._shift = torch.from_numpy(self.normaliser.shift)
        # Where the stem allows it the normalisation lives in its weights: one op less per frame.
        self._raw_input = fold_input_normalisation(model, self._scale, self._shift)
        model = model.to(self.device, memory_format=torch.channels_last).eval()
        self.model = _frozen(model, tuple(meta["input_size"]), self.device)
        h, w = self.input_size
        # An (h, w, 3) float buffer viewed as a 1×3×h×w channels_last tensor: no transpose copy.
        self._hwc = torch.empty((h, w, 3), dtype=torch.float32)
        self._input = self._hwc.permute(2, 0, 1).unsqueeze(0)
        for _ in range(_WARM_UP_RUNS):
            self.predict(np.zeros((h, w, 3), dtype=np.uint8))

    def _fill(self, image_bgr: np.ndarray, out_hwc: torch.Tensor) -> None:
        """Resize and normalise one frame into an (h, w, 3) float tensor in place (torch's
        in-place ops take half the time of numpy's here: 0.22 vs 0.55 ms at 210×280); only
        resize and convert where the model's stem holds the normalisation."""
        resized = self.normaliser.resize(image_bgr)
        if not resized.flags.writeable:  # torch.from_numpy warns on read-only arrays
            resized = resized.copy()
        out_hwc.copy_(torch.from_numpy(resized))
        if not self._raw_input:
            out_hwc.mul_(self._scale).add_(self._shift)

    def predict(self, image_bgr: np.ndarray) -> dict[str, float]:
        """One frame → {indicator name: value in radians / metres}."""
        with torch.inference_mode():
            self._fill(image_bgr, self._hwc)
            y = self.model(self._input.to(self.device))
        return decode_one(y[0].tolist(), self.indicator_set)

    def predict_batch(self, images_bgr: Sequence[np.ndarray] | np.ndarray) -> dict[str, np.ndarray]:
        """Several frames → {indicator name: (N,) array}."""
        h, w = self.input_size
        with torch.inference_mode():
            batch = torch.empty((len(images_bgr), h, w, 3), dtype=torch.float32)
            for i, image in enumerate(images_bgr):
                self._fill(image, batch[i])
            y = self.model(batch.permute(0, 3, 1, 2).to(self.device))
        return decode(y.float().cpu().numpy(), self.indicator_set)
