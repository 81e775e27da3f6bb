"""What every Host driver sees and returns: the Observation in, (HostCommand, new state) out.

Drivers are pure: `decide(obs, state) -> (command, state)` with the driver's own state passed
in and returned explicitly, so they test without SUMO. Which fields a driver may read is part of
its contract:
- the paper's A1-A8 reads `indicators` (perceived), `opponents` (the TORCS-style opponents
  sensor), `lanes` and the Host's own car telemetry;
- DeepDriving reads `dd_indicators`, the lane count of `lanes` and the car's speed;
- the ground-truth autopilot reads the true `snapshot` and `road` (privileged: only it may).
`lanes` is the map's lane layout where the Host is, what a navigation map and a localisation
give a real car: the paper's lane_width and road_width, and how many lanes there are.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol

from cosim.road.road import Road
from cosim.sim.state import HostCommand, Snapshot
from cosim.sim.vehicle import CarParams, CarState


@dataclass(frozen=True)
class LaneLayout:
    """Lanes across the carriageway at the Host's position (rightmost first, d + left)."""

    offsets_m: tuple[float, ...]  # lane centres, carriageway frame (the frame of toMiddle)
    widths_m: tuple[float, ...]

    @staticmethod
    def at(road: Road, s_m: float) -> LaneLayout:
        offsets, widths = road.lanes_at(s_m)
        return LaneLayout(tuple(offsets.tolist()), tuple(widths.tolist()))

    @staticmethod
    def uniform(count: int, width_m: float) -> LaneLayout:
        """`count` lanes of `width_m`, centred on the carriageway (tests, synthetic scenes)."""
        offsets = tuple((j - (count - 1) / 2) * width_m for j in range(count))
        return LaneLayout(offsets, (width_m,) * count)

    @property
    def count(self) -> int:
        return len(self.offsets_m)

    @property
    def road_width_m(self) -> float:
        return sum(self.widths_m)

    def exists(self, lane: int) -> bool:
        return 0 <= lane < len(self.offsets_m)

    def extent(self, lane: int) -> tuple[float, float]:
        c, w = self.offsets_m[lane], self.widths_m[lane]
        return c - w / 2, c + w / 2

    def lane_of(self, d_m: float) -> int:
        """The lane containing d (the nearest one when d is off the carriageway)."""
        best, best_err = 0, math.inf
        for j, (c, w) in enumerate(zip(self.offsets_m, self.widths_m)):
            err = abs(d_m - c) - w / 2
            if err <= 0:
                return j
            if err < best_err:
                best, best_err = j, err
        return best

    def home_lane(self, rule: str = "middle") -> int:
        """Where the Host settles. "middle": the middle lane (the paper's toMiddle -> 0), with an
        even count the one right of the middle marking; "right": the rightmost lane."""
        n = len(self.offsets_m)
        if rule == "right":
            return 0
        return n // 2 if n % 2 else max(0, n // 2 - 1)


@dataclass(frozen=True)
class Observation:
    t_s: float  # simulated time of the snapshot
    snapshot: Snapshot  # the true scene (privileged: only the autopilot reads it)
    road: Road  # the true road (privileged)
    car: CarState  # the Host's own sensors: speed, rpm, gear, wheel speeds, yaw
    car_params: CarParams
    max_speed_mps: float  # the Host's speed cap
    lanes: LaneLayout  # the map's lanes across the carriageway at the Host's position
    indicators: Any = None  # perceived paper indicators (cosim.sensing.affordance.Indicators)
    dd_indicators: Any = None  # perceived DeepDriving fourteen
    opponents: tuple = ()  # opponents-sensor readings (cosim.sensing.opponents)


class Driver(Protocol):
    def initial_state(self, obs: Observation) -> Any: ...

    def decide(self, obs: Observation, state: Any) -> tuple[HostCommand, Any]: ...
