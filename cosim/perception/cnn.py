"""`perception.kind: cnn`: render the Host's camera, run the checkpoint, decode the indicators.

The camera is the one the checkpoint's training data was collected with (its manifest travels
in the checkpoint), so a model never sees a view it was not trained on: a checkpoint that does
not record a valid camera is refused. Evaluation runs use the default appearance. A paper5
model estimates the five indicators, a deepdriving14 model the fourteen; the other set stays
None, and `check_compatible` refuses a checkpoint whose set the driver does not read before a
run starts.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cosim.camera.model import CameraConfig
from cosim.config.io import ConfigError, build
from cosim.perception.checkpoint import load_checkpoint
from cosim.perception.predictor import Predictor
from cosim.perception.seam import Perceived
from cosim.render import render
from cosim.road.road import Road
from cosim.sensing.affordance import (
    DEEPDRIVING14_NAMES,
    DeepDrivingIndicators,
    GroundTruth,
    Indicators,
)
from cosim.sim.state import Snapshot


def checkpoint_camera(meta: dict, path: str | Path) -> CameraConfig:
    """The camera of the checkpoint's training data; ValueError if it records none."""
    camera = (meta.get("manifest") or {}).get("camera")
    if not isinstance(camera, dict):
        raise ValueError(f"{path}: the checkpoint records no camera (manifest.camera)")
    try:
        return build(CameraConfig, camera)
    except ConfigError as error:
        raise ValueError(f"{path}: the checkpoint's camera is not valid ({error})") from None


def check_compatible(checkpoint: str | Path, reads: str) -> dict:
    """The checkpoint's metadata; ConfigError if it is unusable (unreadable, weights that do not
    fit its model, a model that does not run at its input_size, no valid camera) or estimates
    another indicator set than `reads` (a driver's DriverEntry.reads; "truth": any set)."""
    try:  # the model is built, its weights loaded and one frame run: a misfit fails here
        meta = load_checkpoint(checkpoint)[1]
        checkpoint_camera(meta, checkpoint)
    except ValueError as error:
        raise ConfigError(f"perception.checkpoint: {error}") from None
    have = meta.get("indicator_set")
    if reads != "truth" and have != reads:
        raise ConfigError(
            f"perception.checkpoint: {checkpoint} estimates {have} indicators but the "
            f"driver reads {reads}"
        )
    return meta


class CnnEstimator:
    """An Estimator (cosim.perception.seam): camera image -> CNN -> indicators."""

    def __init__(self, checkpoint: str | Path, road: Road, num_threads: int = 1) -> None:
        self.predictor = Predictor(checkpoint, num_threads=num_threads)
        self.road = road
        self.camera = checkpoint_camera(self.predictor.meta, checkpoint)
        self.indicator_set = self.predictor.indicator_set
        self.last_image: np.ndarray | None = None  # for the video writer

    def __call__(self, snap: Snapshot, truth: GroundTruth) -> Perceived:
        image = render(snap, self.road, self.camera)
        self.last_image = image
        v = self.predictor.predict(image)
        if self.indicator_set == "paper5":
            five = Indicators(v["angle"], v["to_middle"], v["d1"], v["d2"], v["d3"])
            return Perceived(five, None, snap.t_s)
        fourteen = DeepDrivingIndicators(*(v[name] for name in DEEPDRIVING14_NAMES))
        return Perceived(None, fourteen, snap.t_s)
