"""The reference lines of procedural networks: seeded loops and open sections.

A line is a tuple of cosim.nets.geometry Segments (straights and circular arcs) in driving order:
the carriageway's LEFT edge (see cosim.nets.random_plan). Loops are counter-clockwise polygons of
rounded corners (a TrackSpec, so they close by construction), some corners pulled in to make
right-hand bends and reverse curves; open sections are traced from straights, single bends and
S-bends. Radii are drawn for the carriageway's middle (at a given road width) and turned into the
left edge's. Frame and units as in cosim.nets.geometry (SUMO's x east, y north, metres).
"""

from __future__ import annotations

import math

import numpy as np

from cosim.nets.geometry import Corner, Segment, TrackSpec, geometry, sample_segments

MIN_RADIUS_M = 105.0  # of the middle; a later change of lanes moves it by up to ~2 m
START_STRAIGHT_M = 200.0  # m of straight at least at the start and the end (Host, Agents)
_LOOP_LENGTH_M = (1800.0, 5000.0)
_OPEN_LENGTH_M = (1800.0, 3500.0)
_MAX_HEADING_RAD = math.radians(110)  # an open section's heading stays this near its start's


class Draws:
    """A plan's random numbers from a SeedSequence entropy list. Only Generator.random() is
    drawn (integers and choices are derived from it), so that the stream does not depend on
    NumPy's integer and choice algorithms."""

    def __init__(self, entropy: list[int]) -> None:
        self.rng = np.random.default_rng(np.random.SeedSequence(entropy))

    def u(self, lo: float = 0.0, hi: float = 1.0) -> float:
        return lo + (hi - lo) * float(self.rng.random())

    def log_u(self, lo: float, hi: float) -> float:
        return math.exp(self.u(math.log(lo), math.log(hi)))

    def int(self, lo: int, hi: int) -> int:
        """lo..hi inclusive."""
        return min(hi, lo + int(self.u() * (hi - lo + 1)))

    def sign(self) -> float:
        return 1.0 if self.u() < 0.5 else -1.0

    def pick(self, options: tuple, weights: tuple[float, ...]):
        w = np.cumsum(weights)
        return options[min(len(options) - 1, int(np.searchsorted(w / w[-1], self.u())))]


def edge_radius(middle_radius_m: float, turn: float, road_width_m: float) -> float:
    """The left edge's radius for a middle radius: inside on a left bend, outside on a right."""
    return middle_radius_m - math.copysign(road_width_m / 2, turn)


def loop_line(r: Draws, road_width_m: float) -> tuple[Segment, ...]:
    """A counter-clockwise polygon of 4-8 rounded corners; ValueError where it does not fit."""
    n = r.int(4, 8)
    size, aspect, spin = r.u(380.0, 750.0), r.u(0.55, 1.0), r.u(0.0, math.tau)
    ang = np.array([(k + r.u(-0.3, 0.3)) * math.tau / n for k in range(n)])
    rad = np.array([size * r.u(0.75, 1.25) for _ in range(n)])
    if n >= 5 and r.u() < 0.65:  # corners pulled in: right-hand bends between left ones
        for k in {r.int(0, n - 1), *([r.int(0, n - 1)] if n >= 7 else [])}:
            rad[k] *= r.u(0.35, 0.65)
    x, y = rad * np.cos(ang), aspect * rad * np.sin(ang)
    c, s = math.cos(spin), math.sin(spin)
    pts = np.stack([x * c - y * s, x * s + y * c], axis=1)
    sides = np.roll(pts, -1, axis=0) - pts
    side_len = np.hypot(*sides.T)
    heading = np.arctan2(sides[:, 1], sides[:, 0])
    turn = np.angle(np.exp(1j * (heading - np.roll(heading, 1))))  # at corner k
    corners = []
    for k in range(n):
        room = 0.5 * min(side_len[k - 1], side_len[k]) - 20.0  # m of each side for its arcs
        if room <= 0:
            raise ValueError("corners too close")
        cap = room / math.tan(abs(turn[k]) / 2)
        radius = edge_radius(r.log_u(MIN_RADIUS_M, 900.0), turn[k], road_width_m)
        if r.u() < 0.3:  # as large as the sides allow: long arcs, reverse curves back to back
            radius = edge_radius(1500.0, turn[k], road_width_m)
        radius = min(radius, cap)
        if radius < edge_radius(MIN_RADIUS_M, turn[k], road_width_m):
            raise ValueError("a corner's sides are too short for the least radius")
        corners.append(Corner(float(pts[k, 0]), float(pts[k, 1]), float(radius)))
    tangent = [q.radius_m * math.tan(abs(t) / 2) for q, t in zip(corners, turn, strict=True)]
    straight = [side_len[k] - tangent[k] - tangent[(k + 1) % n] for k in range(n)]
    first = int(np.argmax(straight))  # the longest straight holds the start (s = 0)
    if straight[first] < 2 * START_STRAIGHT_M:
        raise ValueError("no straight for the start")
    corners = corners[first:] + corners[:first]
    segments = geometry(TrackSpec("plan", "train", 1, road_width_m, 80.0, "", tuple(corners)))
    length = sum(g.length_m for g in segments)
    if not _LOOP_LENGTH_M[0] <= length <= _LOOP_LENGTH_M[1]:
        raise ValueError(f"loop of {length:.0f} m")
    return _placed(segments)


def open_line(r: Draws, road_width_m: float) -> tuple[Segment, ...]:
    """Straights and bends, single or reverse (S-bends), from a straight to a straight."""
    target, h0 = r.u(*_OPEN_LENGTH_M), r.u(0.0, math.tau)
    pieces = [(r.u(START_STRAIGHT_M, 350.0), 0.0)]  # (length m, curvature 1/m)
    heading, total = h0, pieces[0][0]
    while total < target:
        if r.u() < 0.35:  # an S-bend: two reverse curves, back to back or nearly
            first = math.radians(r.u(15.0, 60.0)) * r.sign()
            turns = [first, -math.copysign(math.radians(r.u(15.0, 60.0)), first)]
            gaps = [r.u(0.0, 40.0) if r.u() < 0.5 else 0.0, r.log_u(60.0, 1000.0)]
        else:
            turns = [math.radians(r.u(15.0, 100.0)) * r.sign()]
            gaps = [r.log_u(60.0, 1000.0)]
        for turn, gap in zip(turns, gaps, strict=True):
            if abs(heading + turn - h0) > _MAX_HEADING_RAD:  # keeps the section from coiling
                turn = -turn
            radius = edge_radius(r.log_u(MIN_RADIUS_M, 1200.0), turn, road_width_m)
            pieces.append((radius * abs(turn), math.copysign(1.0 / radius, turn)))
            pieces += [(gap, 0.0)] if gap > 0 else []
            heading += turn
            total += radius * abs(turn) + gap
    if pieces[-1][1] != 0.0:
        pieces.append((START_STRAIGHT_M, 0.0))
    pieces[-1] = (max(pieces[-1][0], START_STRAIGHT_M), 0.0)
    segments, x, y, h = [], 0.0, 0.0, h0
    for length, k in pieces:
        segments.append(Segment(x, y, h, length, k))
        x, y = (float(v) for v in segments[-1].point(length))
        h += k * length
    return _placed(tuple(segments))


def _placed(segments: tuple[Segment, ...]) -> tuple[Segment, ...]:
    """The line moved so that its bounding box starts near (200, 200) m, by whole metres."""
    _, pts = sample_segments(segments, 10.0)
    dx, dy = (200.0 - math.floor(v) for v in pts.min(axis=0))
    return tuple(
        Segment(g.x0_m + dx, g.y0_m + dy, g.heading0_rad, g.length_m, g.curvature_1pm)
        for g in segments
    )


def has_s_bend(segments: tuple[Segment, ...], max_gap_m: float = 60.0) -> bool:
    """Two bends of opposite hand with at most max_gap_m of straight between them."""
    last_k, gap = 0.0, math.inf
    for g in segments:
        if g.curvature_1pm == 0.0:
            gap += g.length_m
            continue
        if last_k * g.curvature_1pm < 0 and gap <= max_gap_m:
            return True
        last_k, gap = g.curvature_1pm, 0.0
    return False
