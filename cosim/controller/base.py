"""What every Host driver sees and returns: the Observation in, (HostCommand, new state) out.

Drivers are pure: `decide(obs, state) -> (command, state)` with the driver's own state passed
in and returned explicitly, so they test without SUMO. Which fields a driver may read is part of
its contract: the paper's A1-A8 reads `indicators` (perceived), `opponents` (the TORCS-style
opponents sensor) and the Host's own car telemetry; DeepDriving reads only `dd_indicators` and
the car's speed; the ground-truth autopilot reads the true `snapshot` and `road`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

from cosim.road import Road
from cosim.state import HostCommand, Snapshot
from cosim.vehicle import CarParams, CarState


@dataclass(frozen=True)
class Observation:
    t_s: float  # simulated time of the snapshot
    snapshot: Snapshot  # the true scene (privileged: only the autopilot reads it)
    road: Road  # the true road (privileged)
    car: CarState  # the Host's own sensors: speed, rpm, gear, wheel speeds, yaw
    car_params: CarParams
    max_speed_mps: float  # the Host's speed cap
    indicators: Any = None  # perceived paper indicators (cosim.affordance.Indicators)
    dd_indicators: Any = None  # perceived DeepDriving fourteen
    opponents: tuple = ()  # opponents-sensor readings (cosim.sensors)


class Driver(Protocol):
    def initial_state(self, obs: Observation) -> Any: ...

    def decide(self, obs: Observation, state: Any) -> tuple[HostCommand, Any]: ...
