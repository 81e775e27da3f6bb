"""Contacts between cars: exact oriented-box overlap, contact episodes, kind and damage points.

SUMO only checks vehicles mapped to the same lane, so it misses side-swipes by a Host that
straddles a lane boundary (measured, see design.md). Every step the bridge therefore also tests
the cars' footprints (rectangles of length x width around the centre, rotated by yaw) for
overlap with the separating-axis theorem, and merges SUMO's own reports in.

A contact EPISODE between two cars begins on the first step they touch and ends once they have
been apart for `separation_s`; each episode is reported once, on the step it began.

Kind, seen from the pair's geometry: the axis of least penetration tells how the boxes meet. If
it is one of the cars' length axes the cars touch end to end: "rear" when they head the same
way (within 90 degrees), "frontal" when they head towards each other; otherwise "side".

Damage points: one point per km/h of impact speed (the norm of the difference of the two
velocity vectors), at least 1 point per contact, so a touch at walking pace still counts.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np

from cosim.state import Contact

MPS_TO_KMH = 3.6  # km/h per m/s


def damage_points(rel_speed_mps: float) -> float:
    """Damage of one contact: 1 point per km/h of impact speed, at least 1."""
    return float(max(1, round(rel_speed_mps * MPS_TO_KMH)))


def box_corners(x: float, y: float, yaw: float, length: float, width: float) -> np.ndarray:
    """(4, 2) corners of a car's footprint, centre (x, y), heading yaw (rad, CCW from +x)."""
    c, s = math.cos(yaw), math.sin(yaw)
    hl, hw = length / 2, width / 2
    local = ((hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw))
    return np.array([(x + c * lx - s * ly, y + s * lx + c * ly) for lx, ly in local])


def penetration(a: Sequence[float], b: Sequence[float]) -> tuple[float, int] | None:
    """Overlap of two boxes (x, y, yaw, length, width) by the separating-axis theorem.

    Returns (depth_m, axis) with the least penetration depth and its axis index — 0/1: a's
    length/width axis, 2/3: b's — or None when the boxes do not overlap (touching is apart).
    """
    ax, ay, ayaw, al, aw = a
    bx, by, byaw, bl, bw = b
    ca, sa, cb, sb = math.cos(ayaw), math.sin(ayaw), math.cos(byaw), math.sin(byaw)
    axes = ((ca, sa), (-sa, ca), (cb, sb), (-sb, cb))
    dx, dy = bx - ax, by - ay
    best: tuple[float, int] | None = None
    for k, (ux, uy) in enumerate(axes):
        # Half-extent of each box along the axis u: sum of |half-side . u|.
        ra = al / 2 * abs(ca * ux + sa * uy) + aw / 2 * abs(-sa * ux + ca * uy)
        rb = bl / 2 * abs(cb * ux + sb * uy) + bw / 2 * abs(-sb * ux + cb * uy)
        depth = ra + rb - abs(dx * ux + dy * uy)
        if depth <= 0.0:
            return None
        if best is None or depth < best[0]:
            best = (depth, k)
    return best


def contact_kind(axis: int, yaw_a: float, yaw_b: float) -> str:
    """rear / frontal / side from the least-penetration axis (see the module docstring)."""
    if axis in (1, 3):
        return "side"
    same_way = math.cos(yaw_a - yaw_b) > 0.0
    return "rear" if same_way else "frontal"


def candidate_pairs(x: np.ndarray, y: np.ndarray, reach: np.ndarray) -> Iterable[tuple[int, int]]:
    """Index pairs whose centres are closer than the sum of their half-diagonals (broad phase)."""
    n = len(x)
    if n < 2:
        return ()
    dx = x[:, None] - x[None, :]
    dy = y[:, None] - y[None, :]
    limit = reach[:, None] + reach[None, :]
    close = np.triu(dx * dx + dy * dy < limit * limit, k=1)
    return zip(*np.nonzero(close))


class ContactTracker:
    """Turns per-step overlaps (and SUMO's reports) into contact episodes."""

    def __init__(self, step_s: float, separation_s: float = 0.5) -> None:
        self._apart_steps = max(1, int(round(separation_s / step_s)))
        self._active: dict[tuple[str, str], int] = {}  # pair -> steps since last seen touching

    def update(
        self,
        t_s: float,
        ids: Sequence[str],
        boxes: np.ndarray,
        speeds_mps: np.ndarray,
        sumo_pairs: Iterable[tuple[str, str]] = (),
    ) -> list[Contact]:
        """New contact episodes this step. boxes: (n, 5) rows of x, y, yaw, length, width."""
        touching: dict[tuple[str, str], tuple[str, int, int, int]] = {}
        index = {vid: i for i, vid in enumerate(ids)}
        reach = 0.5 * np.hypot(boxes[:, 3], boxes[:, 4])
        for i, j in candidate_pairs(boxes[:, 0], boxes[:, 1], reach):
            hit = penetration(boxes[i], boxes[j])
            if hit is not None:
                a, b = sorted((ids[i], ids[j]))
                touching[(a, b)] = ("geometry", hit[1], index[a], index[b])
        for collider, victim in sumo_pairs:
            pair = tuple(sorted((collider, victim)))
            if pair not in touching and pair[0] in index and pair[1] in index:
                i, j = index[pair[0]], index[pair[1]]
                hit = penetration(boxes[i], boxes[j])
                touching[pair] = ("sumo", hit[1] if hit else 0, i, j)
            elif pair in touching:
                touching[pair] = ("sumo",) + touching[pair][1:]
        new: list[Contact] = []
        for pair, (source, axis, i, j) in touching.items():
            if pair not in self._active:
                vi = speeds_mps[i] * np.array([math.cos(boxes[i, 2]), math.sin(boxes[i, 2])])
                vj = speeds_mps[j] * np.array([math.cos(boxes[j, 2]), math.sin(boxes[j, 2])])
                rel = float(np.hypot(*(vi - vj)))
                kind = contact_kind(axis, float(boxes[i, 2]), float(boxes[j, 2]))
                new.append(Contact(t_s, pair[0], pair[1], kind, rel, source, damage_points(rel)))
            self._active[pair] = 0
        for pair in list(self._active):
            if pair not in touching:
                self._active[pair] += 1
                if self._active[pair] >= self._apart_steps:
                    del self._active[pair]
        return new
