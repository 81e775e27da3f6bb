"""`perception.kind: cnn`: render the Host's camera, run the checkpoint, decode the indicators.

The camera is the one the checkpoint's training data was collected with (its manifest travels
in the checkpoint), so a model never sees a view it was not trained on; evaluation runs use the
default appearance. A paper5 model estimates the five indicators, a deepdriving14 model the
fourteen; the set a model does not estimate is filled with ground truth and must not drive
(`check_compatible` refuses such pairs before a run starts).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from cosim.affordance import DeepDrivingIndicators, Indicators, ground_truth
from cosim.configio import ConfigError, build
from cosim.perception.checkpoint import read_checkpoint
from cosim.perception.evaluate import Predictor
from cosim.perception.oracle import Perceived
from cosim.render import CameraConfig, render
from cosim.road import Road
from cosim.state import Snapshot

NEEDS = {"a1a8": "paper5", "deepdriving": "deepdriving14"}  # controller -> indicator set it reads


def checkpoint_camera(meta: dict) -> CameraConfig:
    """The camera of the checkpoint's training data (default camera if it was not recorded)."""
    manifest = meta.get("dataset_manifest") or meta.get("manifest") or {}
    camera = manifest.get("camera") or {}
    try:
        return build(CameraConfig, camera)
    except ConfigError:
        return CameraConfig()


def check_compatible(checkpoint: str | Path, controller_kind: str) -> dict:
    """The checkpoint's metadata; ConfigError if it cannot drive this controller."""
    try:
        meta = read_checkpoint(checkpoint).get("meta", {})
    except ValueError as error:
        raise ConfigError(f"perception.checkpoint: {error}") from None
    need = NEEDS.get(controller_kind)
    have = meta.get("indicator_set")
    if need is not None and have != need:
        raise ConfigError(
            f"perception.checkpoint: {checkpoint} estimates {have} indicators but "
            f"controller.kind {controller_kind} reads {need}"
        )
    return meta


class CnnEstimator:
    """An Estimator for cosim.perception.oracle.RateLimited: camera image -> CNN -> indicators."""

    def __init__(self, checkpoint: str | Path, road: Road, num_threads: int = 1) -> None:
        self.predictor = Predictor(checkpoint, num_threads=num_threads)
        self.road = road
        self.camera = checkpoint_camera(self.predictor.meta)
        self.indicator_set = self.predictor.indicator_set
        self.last_image: np.ndarray | None = None  # for the video writer

    def __call__(self, snap: Snapshot) -> Perceived:
        image = render(snap, self.road, self.camera)
        self.last_image = image
        v = self.predictor.predict(image)
        true5, true14 = ground_truth(snap, self.road)
        if self.indicator_set == "paper5":
            five = Indicators(v["angle"], v["to_middle"], v["d1"], v["d2"], v["d3"])
            return Perceived(five, true14, snap.t_s)
        names = [f.name for f in dataclasses.fields(DeepDrivingIndicators)]
        fourteen = DeepDrivingIndicators(**{n: v[n] for n in names if n in v})
        return Perceived(true5, fourteen, snap.t_s)
