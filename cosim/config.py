"""The run configuration: every key, its default, unit and reason, in one tree of dataclasses.

Experiment YAML files hold only what differs from these defaults. `load_run_config` reads a file,
applies `--set key.path=value` overrides, and builds a frozen `RunConfig`; any error is a one-line
`ConfigError` naming the key path (see cosim.configio).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from cosim.affordance import IndicatorNoise
from cosim.configio import (
    ConfigError,
    build,
    load_yaml,
    param,
    parse_override,
    reference_markdown,
    set_path,
    to_dict,
)
from cosim.controller.a1a8 import A1A8Params
from cosim.controller.autopilot import AutopilotParams
from cosim.controller.deepdriving import DeepDrivingParams
from cosim.sensors import SensorNoise
from cosim.vehicle import CarParams

DEFAULT_MIX = {"normal": 0.5, "aggressive": 0.2, "slow": 0.1, "zigzag": 0.2}


@dataclass(frozen=True)
class AgentsConfig:
    count: int = param(20, "background cars SUMO drives (the paper: 20)", min=0)
    behaviours: dict[str, float] = param(
        DEFAULT_MIX, "share of each behaviour profile among the Agents (normalised to 1)"
    )
    profiles: dict[str, dict[str, Any]] = param(
        {}, "extra or replacing profiles: name -> SUMO vType attributes (see behaviours.yaml)"
    )
    min_gap_m: float = param(
        12.0, "m, bumper-to-bumper gap between Agents in one lane at the start", min=0.5
    )
    clear_behind_m: float = param(
        40.0, "m, no Agent starts this close behind the Host: it starts slower", min=0
    )
    clear_ahead_m: float = param(40.0, "m, no Agent starts this close ahead of the Host", min=0)
    lead_gap_m: float | None = param(
        None, "m; when set, the first Agent starts this far ahead of the Host, in its lane", min=1
    )


@dataclass(frozen=True)
class HostConfig:
    max_speed_kmh: float = param(74.0, "km/h, the Host's speed cap (the paper: 74)", min=1)
    start_s_m: float = param(0.0, "m along the route where the Host's centre starts", min=0)
    start_lane: int = param(
        -1, "SUMO lane index to start in (0 = rightmost); -1 = the middle lane, -2 = the leftmost"
    )
    start_speed_kmh: float = param(40.0, "km/h at the start", min=0)
    car: CarParams = param(CarParams(), "the Host's car model (cosim.vehicle)")


@dataclass(frozen=True)
class ControllerConfig:
    kind: Literal["autopilot", "a1a8", "deepdriving"] = param(
        "a1a8", "who drives the Host: the paper's A1-A8, DeepDriving, or the ground-truth autopilot"
    )
    autopilot: AutopilotParams = param(AutopilotParams(), "the ground-truth driver")
    a1a8: A1A8Params = param(A1A8Params(), "the paper's controller (cosim.controller.a1a8)")
    deepdriving: DeepDrivingParams = param(
        DeepDrivingParams(), "Chen et al.'s controller (cosim.controller.deepdriving)"
    )


@dataclass(frozen=True)
class PerceptionConfig:
    kind: Literal["oracle", "cnn"] = param(
        "oracle", "where the Host's indicators come from: ground truth, or a trained CNN"
    )
    noise: IndicatorNoise = param(
        IndicatorNoise(), "Gaussian std per indicator added to the oracle's (physical units)"
    )
    checkpoint: str | None = param(None, "the CNN's checkpoint file (kind: cnn)")
    rate_hz: float = param(
        15.0, "Hz, new indicators this often, held in between (paper: CNN ~15 Hz)", min=0.1
    )


@dataclass(frozen=True)
class SensorsConfig:
    range_m: float = param(
        60.0, "m along the road, the opponents sensor's range (paper: 60)", min=0
    )
    noise: SensorNoise = param(SensorNoise(), "Gaussian std per opponents reading (0: exact)")


@dataclass(frozen=True)
class SumoConfig:
    lateral_resolution_m: float = param(
        0.8,
        "m, SUMO sublane width; > 0 enables the sublane model (lcSigma zigzag, lateral gaps)",
        min=0,
    )


@dataclass(frozen=True)
class OutputConfig:
    trajectories: bool = param(False, "write trajectories.csv.gz (every car, every step)")
    plot: bool = param(True, "write run.png: the Host's speed and lateral position along the lap")
    video: bool = param(False, "write camera.mp4 (camera, bird's-eye view and indicator bars)")


@dataclass(frozen=True)
class RunConfig:
    network: str = param("test", "a shipped track name or a path to any SUMO .net.xml")
    route: tuple[str, ...] = param(
        (), "the Host's route as an edge list; empty = a closed loop found in the network"
    )
    laps: float = param(1.0, "laps of the loop (fractions allowed) before the run ends", min=0)
    duration_s: float | None = param(
        None, "s of simulated time; when set it ends the run instead of laps", min=0
    )
    step_s: float = param(
        1 / 30, "s per SUMO step (TORCS image rate in the paper: 30 Hz)", min=1e-3
    )
    seed: int = param(0, "seeds SUMO, the agents' placement and every random choice", min=0)
    agents: AgentsConfig = param(AgentsConfig(), "the background traffic")
    host: HostConfig = param(HostConfig(), "the externally driven car")
    controller: ControllerConfig = param(ControllerConfig(), "the Host's driver")
    perception: PerceptionConfig = param(PerceptionConfig(), "the Host's indicators")
    sensors: SensorsConfig = param(SensorsConfig(), "the Host's opponents sensor")
    sumo: SumoConfig = param(SumoConfig(), "SUMO options beyond the fixed ones")
    output: OutputConfig = param(OutputConfig(), "what a run writes besides metrics.json")


def load_run_config(
    path: str | Path | None, overrides: tuple[str, ...] | list[str] = ()
) -> RunConfig:
    """Read an experiment YAML (or none: all defaults), apply `a.b=value` overrides, build."""
    data = load_yaml(path) if path is not None else {}
    return config_from_dict(data, overrides)


def config_from_dict(
    data: dict[str, Any], overrides: tuple[str, ...] | list[str] = ()
) -> RunConfig:
    for text in overrides:
        key, value = parse_override(text)
        data = set_path(data, key, value)
    return build(RunConfig, data)


REFERENCE_INTRO = """\
# Configuring runs and sweeps

**Experiment files** (`experiments/*.yaml`) hold only what differs from the defaults listed
below. Nested keys are nested YAML mappings:

```yaml
network: test
laps: 1
agents:
  count: 20
controller:
  kind: a1a8
```

Every key is checked: an unknown key, a wrong type or an out-of-range value is a one-line error
naming the key path (`agents.count: expected a value >= 0, got -3`), exit code 2, and nothing is
run or written. `cosim config show FILE` prints the fully resolved configuration.

**`--set KEY.PATH=VALUE`** overrides one key on the command line (repeatable); the value is
parsed as YAML, so `--set agents.count=4`, `--set output.video=true`,
`--set route=[e0,e1]` and `--set 'agents.behaviours={normal: 1.0}'` all work. Overrides apply
after the file, in order.

**Sweep files** (`cosim sweep SWEEP.yaml --out DIR`) run many variants of one experiment:

```yaml
base: quickstart.yaml          # beside the sweep file, or relative to the working directory
set: {laps: 0.5, output: {video: false}}   # fixed overrides: dotted paths or nested mappings
grid:                          # the cartesian product, first key outermost
  agents.count: [0, 10, 20]
  seed: [0, 1, 2]
  controller.kind:             # an axis as a mapping: a value with overrides of its own
    a1a8: {perception.checkpoint: models/compact.pt}
    deepdriving: {perception.checkpoint: models/compact14.pt}
```

In `set`, a nested mapping under a config section (`agents: {count: 3}`) changes only the keys
it names; a mapping-valued key (`agents.behaviours`, `agents.profiles`) is replaced whole. A key
may be given in `set` or `grid`, not both. `cosim sweep ... --set KEY=VALUE` adds to `set`, and
`--dry-run` checks every point and lists their names. Every point's configuration is built
before anything runs. The module docstrings of `cosim/sweep_spec.py` (the file format, point
names) and `cosim/sweep.py` (the output folder, resuming, exit codes) say the rest.

"""


def reference() -> str:
    """docs/config.md: how experiment files work, then every key of the run, collection and
    training configurations (generated)."""
    from cosim.collect import CollectConfig, ScenarioConfig  # imported here: both import us
    from cosim.perception.train_config import TrainConfig

    note = "<!-- Generated by `cosim config reference --out docs/config.md`; do not edit. -->\n\n"
    return "\n".join(
        [
            note + REFERENCE_INTRO + reference_markdown(RunConfig, "Run configuration reference"),
            reference_markdown(CollectConfig, "Collection configuration (`cosim collect`)"),
            reference_markdown(
                ScenarioConfig, "One collection scenario (`scenarios.NAME`)", "scenarios.NAME."
            ),
            reference_markdown(
                TrainConfig,
                "Training configuration (`cosim train`; empty: the model's default recipe, "
                "cosim/perception/train_config.py)",
            ),
        ]
    )


__all__ = [
    "ConfigError",
    "RunConfig",
    "load_run_config",
    "config_from_dict",
    "reference",
    "to_dict",
]
