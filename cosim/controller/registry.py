"""The Host's drivers by name: how to build each and which indicators its perception must give.

`controller.kind` in a run's configuration is a key of DRIVERS, and `controller.<kind>` holds
that driver's parameters (the `params` dataclass), so a driver's name, parameters and needs are
stated here once.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

from cosim.controller.a1a8 import A1A8, A1A8Params
from cosim.controller.autopilot import Autopilot, AutopilotParams
from cosim.controller.base import Driver
from cosim.controller.deepdriving import DeepDriving, DeepDrivingParams


@dataclass(frozen=True)
class DriverEntry:
    build: Callable[[Any, int], Driver]  # (its params, the run's seed) -> a Driver
    params: type  # the dataclass of its parameters: the config section controller.<kind>
    # The indicator set its perception must estimate: "paper5" (Indicators), "deepdriving14"
    # (DeepDrivingIndicators), or "truth" (it reads the true scene, any perception will do).
    reads: Literal["paper5", "deepdriving14", "truth"]
    summary: str


DRIVERS: dict[str, DriverEntry] = {
    "autopilot": DriverEntry(
        lambda p, seed: Autopilot(p, seed=seed), AutopilotParams, "truth",
        "the ground-truth driver (Stanley steering, IDM following; data collection)",
    ),
    "a1a8": DriverEntry(
        lambda p, seed: A1A8(p), A1A8Params, "paper5",
        "the paper's A1-A8 on the five indicators and the opponents sensor",
    ),
    "deepdriving": DriverEntry(
        lambda p, seed: DeepDriving(p), DeepDrivingParams, "deepdriving14",
        "Chen et al.'s controller on the fourteen indicators, no sensor",
    ),
}  # fmt: skip
DriverKind = Literal[tuple(DRIVERS)]  # the names, for the config's type check and reference


def make_driver(kind: str, params: Any, seed: int) -> Driver:
    """The driver `kind` with its parameters (KeyError for an unknown kind: the config checks)."""
    return DRIVERS[kind].build(params, seed)
