"""Unit conversions and angle arithmetic shared by every layer (SUMO's own live in the bridge)."""

from __future__ import annotations

import math

KMH_PER_MPS = 3.6  # km/h in one m/s
G_MPS2 = 9.81  # m/s^2, gravity at the surface


def wrap_angle(a_rad: float) -> float:
    """a in (-pi, pi]."""
    a = math.remainder(a_rad, math.tau)
    return math.pi if a <= -math.pi else a
