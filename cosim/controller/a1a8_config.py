"""A1-A8's parameters and its state between decisions (cosim.controller.a1a8 has the algorithms).

Every parameter keeps the paper's name where it has one; an addition says so and why (the
readings and the tries behind each value: cosim.controller.a1a8's docstring). The state is
what one decision hands the next, passed in and returned explicitly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

from cosim.controller.agentstate import AgentParams


@dataclass(frozen=True)
class A1A8Params:
    # A1 STEER
    road_width_margin_m: float = 1.0  # m added to the carriageway for road_width (13 = 3 x 4 + 1)
    # A2 GETOFFSET
    parms_m: float = 0.05  # m the offset moves per decision toward the overtaking lane
    return_m: float = 0.03  # m per decision back toward the home lane ("slowly to zero")
    blocked_d2_m: float = 10.0  # m, the paper's D2 < 10: the Host's lane is occupied
    blocked_headway_s: float = 1.0  # s of Host speed added to blocked_d2_m (addition)
    free_di_m: float = 10.0  # m, the paper's D1 > 10 / D3 > 10: that lane is free ahead
    agent_side_frac: float = 0.375  # of the lane width: the paper's 1.5 m of a 4 m lane
    rear_gap_m: float = 5.0  # m bumper gap to a car behind in the lane entered (addition)
    rear_ttc_s: float = 3.0  # s of that car's closing speed added to rear_gap_m (addition)
    home_lane: Literal["middle", "right"] = "right"  # where the offset returns (see docstring)
    return_ahead_m: float = 40.0  # m, no return into a lane with a slower car this close ahead
    # Lane drops and the ends of added lanes, from the map (addition; docs/controller.md):
    lane_end_time_s: float = 8.0  # s of travel: a lane ending within this is left, not entered
    lane_end_min_m: float = 80.0  # m, ... and within this at least, whatever the speed
    lane_end_margin_m: float = 15.0  # m short of a lane's end where a Host with no room stops
    # A3 FILTERS
    # The paper's parm1 (weight of A1's steer) falls from 1 at near_gap_m to 0 at full_gap_m,
    # parm2 (weight of the steer parallel to the Agent) rises from 0 to parm2_max: TORCS bt's
    # filterSColl, which A3 comes from (docs/controller.md, "Beside traffic")
    near_gap_m: float = 3.0  # m edge to edge: an Agent alongside this close is "near" (bt's)
    full_gap_m: float = 1.5  # m edge to edge: this close, A1's steer has no weight left (bt's)
    parm2_max: float = 2.0  # weight of the parallel steer at full_gap_m (bt's 2)
    # m/s^2 A1's steer is held to at the Host's speed, kinematically (v^2 tan(delta) /
    # wheelbase): the tyres' grip, mu g, with the understeer at it; 0: no limit (addition)
    max_lateral_accel_mps2: float = 12.0
    # A4 ACCEL / ALLOWEDSPEED
    lateral_accel_mps2: float = 5.0  # m/s^2 in a bend: about half the tyres' grip
    kappa_baseline_m: float = 10.0  # m travelled between the tangent estimates differenced
    kappa_smoothing: float = 0.3  # weight of a new curvature estimate (exponential average)
    follow_decel_mps2: float = 2.5  # m/s^2 the following speed plans to brake with (addition)
    follow_headway_s: float = 0.5  # s of time gap kept behind the front Agent (addition)
    follow_gap_m: float = 2.0  # m bumper gap kept at equal speeds besides the headway
    follow_margin_m: float = 0.5  # m added each side of the A8 path for following (addition)
    # A5 TCS
    tcs_slip_mps: float = 2.0  # m/s, the paper's TCSslip
    tcs_range_mps: float = 10.0  # m/s, the paper's TCSrange
    # A7 ABS
    abs_speed_mps: float = 3.0  # m/s, the paper's ABSspeed
    abs_slip_mps: float = 2.0  # m/s, the paper's ABSslip
    abs_range_mps: float = 5.0  # m/s, the paper's ABSrange
    # whose speed A7 compares with the car's: the "average" of the four wheels (the paper's) or
    # the "slowest" wheel (an option: no clear gain in the sweeps, docs/controller.md)
    abs_wheel: Literal["average", "slowest"] = "average"
    # A8 AGENTSTATE: its own parameters (cosim.controller.agentstate)
    a8: AgentParams = field(default_factory=AgentParams)

    def __post_init__(self) -> None:
        if self.max_lateral_accel_mps2 < 0.0:
            raise ValueError(
                f"max_lateral_accel_mps2: must be >= 0 (0: no cap), got "
                f"{self.max_lateral_accel_mps2}"
            )
        if not 0.0 <= self.full_gap_m < self.near_gap_m:
            raise ValueError(
                f"full_gap_m: must be >= 0 and below near_gap_m ({self.near_gap_m} m), "
                f"got {self.full_gap_m}"
            )


@dataclass(frozen=True)
class A1A8State:
    offset_m: float = math.nan  # A2's lateral target, carriageway frame (+ left)
    target_lane: int = -1  # SUMO lane index whose centre the offset moves to; -1: not yet set
    target_centre_m: float = math.nan  # that lane's centre, to follow it where lanes renumber
    returning: bool = False  # the target is the way home (return_m), not an overtake (parms_m)
    tangent_rad: float = math.nan  # road tangent estimate at the last curvature update
    travelled_m: float = 0.0  # since that estimate
    kappa_per_m: float = 0.0  # smoothed curvature estimate
    last_angle_rad: float = math.nan  # the last perceived Angle: a change = a new frame
    last_t_s: float = math.nan
    agent_state: int = 0  # the last A8 state (for logs)
    lane_changes: int = 0  # lane changes A2 decided


def replace_state(st: A1A8State, **changes: object) -> A1A8State:
    """dataclasses.replace for A1A8State (no __post_init__): its dict copied (8 -> 1.5 µs)."""
    new = object.__new__(A1A8State)
    new.__dict__.update(st.__dict__, **changes)
    return new


__all__ = ["A1A8Params", "A1A8State", "replace_state"]
