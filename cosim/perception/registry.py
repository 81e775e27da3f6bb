"""The Host's estimators by name: how to build each and which indicator sets it gives.

`perception.kind` in a run's configuration is a key of ESTIMATORS or, for an estimator of the
user's own, `package.module:ClassName` (docs/plugins.md), loaded here into the same kind of
entry, its keyword parameters coming from `perception.params`. An entry is built with the
run's perception section, the Road and the run's seed; the CNN's entry imports torch only
for perception.runtime torch (cosim.perception.runtime).
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from cosim.config.io import ConfigError
from cosim.config.plugins import check_keywords, entry_of, instantiate, load_class, summary_of
from cosim.paths import REPO_ROOT, staged
from cosim.perception.oracle import OracleEstimator
from cosim.perception.seam import Estimator
from cosim.road.road import Road

# Which sets an estimator fills: "both" (the oracle), one of them, "checkpoint" (the CNN: what
# its checkpoint says), or "unknown" (a plugin that does not say: it is not checked).
Gives = Literal["both", "paper5", "deepdriving14", "checkpoint", "unknown"]
ESTIMATOR_METHODS = ("__call__",)  # the Estimator protocol (cosim.perception.seam)
SUPPLIED = ("road", "seed")  # keywords cosim passes a plugin's constructor when it takes them


@dataclass(frozen=True)
class EstimatorEntry:
    # (the run's perception section, the Road, the run's seed) -> an Estimator
    build: Callable[[Any, Road, int], Estimator]
    gives: Gives
    summary: str


def resolve_checkpoint(path: str | None) -> Path:
    """A staged copy (cosim.paths.staged_inputs), the path as given, or else relative to the
    repository (`models/compact.pt`)."""
    if path is None:
        raise ConfigError("perception.checkpoint: required with perception.kind cnn")
    copy = staged("checkpoint", path)
    if copy is not None:
        return copy
    for candidate in (Path(path), REPO_ROOT / path):
        if candidate.is_file():
            return candidate
    raise ConfigError(f"perception.checkpoint: {path}: no such file")


def _cnn(section: Any, road: Road, seed: int) -> Estimator:
    from cosim.perception.cnn import CnnEstimator  # loads OpenCV's dnn, or torch

    return CnnEstimator(resolve_checkpoint(section.checkpoint), road, section.runtime)


ESTIMATORS: dict[str, EstimatorEntry] = {
    "oracle": EstimatorEntry(
        lambda section, road, seed: OracleEstimator(section.noise, seed), "both",
        "the true indicators, with perception.noise added",
    ),
    "cnn": EstimatorEntry(
        _cnn, "checkpoint", "a trained CNN on the Host's camera (perception.checkpoint)"
    ),
}  # fmt: skip


def estimator_entry(kind: str) -> EstimatorEntry:
    """The entry of a built-in name or of a `package.module:ClassName`; ValueError (one line)
    for an unknown name, a class that cannot be loaded or does not implement the protocol."""
    return entry_of(kind, ESTIMATORS, _plugin)


@functools.cache
def _plugin(path: str) -> EstimatorEntry:
    cls = load_class(path, "Estimator", ESTIMATOR_METHODS)
    gives = getattr(cls, "indicator_set", "unknown")
    if gives not in ("both", "paper5", "deepdriving14", "unknown"):
        raise ValueError(
            f"{path}: indicator_set = {gives!r}: expected both, paper5 or deepdriving14"
        )

    def build(section: Any, road: Road, seed: int) -> Estimator:
        return instantiate(cls, section.params, {"road": road, "seed": seed})

    return EstimatorEntry(build, gives, summary_of(cls, path))


def check_estimator_params(kind: str, params: Mapping[str, Any]) -> None:
    """ValueError (one line) unless `params` are keywords the estimator `kind` takes (a
    built-in one takes none: its settings are the other perception keys)."""
    if kind in ESTIMATORS:
        if params:
            raise ValueError(
                f"only for an estimator given as package.module:ClassName; {kind} is set by "
                "the other perception keys"
            )
        return
    estimator_entry(kind)
    check_keywords(load_class(kind, "Estimator", ESTIMATOR_METHODS), params, SUPPLIED)


def check_gives(kind: str, reads: str) -> None:
    """ValueError (one line) if the estimator `kind` says it gives another indicator set than
    a driver that reads `reads` needs (a CNN is checked against its checkpoint instead)."""
    gives = estimator_entry(kind).gives
    if reads != "truth" and gives in ("paper5", "deepdriving14") and gives != reads:
        raise ValueError(f"{kind} estimates {gives} indicators but the driver reads {reads}")


def make_estimator(section: Any, road: Road, seed: int) -> Estimator:
    """The estimator of a run's perception section (its kind and settings)."""
    return estimator_entry(section.kind).build(section, road, seed)
