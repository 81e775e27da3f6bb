"""Track geometry: a spec's corners -> the exact centreline of straights and fillet arcs.

A spec is a closed polygon of corner points listed COUNTER-CLOCKWISE; every corner is rounded by a
fillet (a circular arc tangent to both adjacent sides) of the given radius, so the loop closes by
construction. Frame: SUMO's network frame (x east, y north, metres); the nets keep it (no offset
normalisation). The loop is driven counter-clockwise with right-hand traffic: lane 0 (SUMO's
rightmost) is the OUTER lane on left-hand bends, lane n-1 the inner one.

s = 0 (the start) is the middle of the straight part of side 0 (corner 0 -> corner 1); s grows in
driving order.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

_GRASS_M = 20.0  # least gap between carriageway edges of different parts of the loop
_CLEARANCE_WINDOW_M = 60.0  # along-loop separation beyond which points are "different parts"


@dataclass(frozen=True)
class Corner:
    x_m: float
    y_m: float
    radius_m: float


@dataclass(frozen=True)
class TrackSpec:
    name: str
    role: str
    lanes: int
    lane_width_m: float
    speed_limit_kmh: float
    description: str
    corners: tuple[Corner, ...]
    variants: tuple[int, ...] = ()

    @property
    def road_width_m(self) -> float:
        return self.lanes * self.lane_width_m

    def variant(self, lanes: int) -> TrackSpec:
        """The same centreline with another lane count (same lane width): NAME_<lanes>lane."""
        return replace(self, name=f"{self.name}_{lanes}lane", lanes=lanes, variants=())

    def expanded(self) -> list[TrackSpec]:
        return [self] + [self.variant(n) for n in self.variants]


@dataclass(frozen=True)
class Segment:
    """A straight (curvature 0) or a circular arc; signed curvature, positive = left turn."""

    x0_m: float
    y0_m: float
    heading0_rad: float
    length_m: float
    curvature_1pm: float

    def point(self, s_m: np.ndarray | float) -> np.ndarray:
        s = np.asarray(s_m, dtype=float)
        h0, k = self.heading0_rad, self.curvature_1pm
        if k == 0.0:
            dx, dy = s * math.cos(h0), s * math.sin(h0)
        else:
            dx = (np.sin(h0 + k * s) - math.sin(h0)) / k
            dy = -(np.cos(h0 + k * s) - math.cos(h0)) / k
        return np.stack([self.x0_m + dx, self.y0_m + dy], axis=-1)


def _corner_name(spec: TrackSpec, i: int) -> str:
    i %= len(spec.corners)
    return f"corner {i} ({spec.corners[i].x_m:g}, {spec.corners[i].y_m:g})"


@lru_cache(maxsize=64)
def geometry(spec: TrackSpec) -> tuple[Segment, ...]:
    """The loop as straights and fillet arcs from s = 0 (mid-way along side 0's straight)."""
    pts = np.array([[c.x_m, c.y_m] for c in spec.corners])
    n = len(pts)
    if n < 3:
        raise ValueError("a loop needs at least 3 corners")
    sides = np.roll(pts, -1, axis=0) - pts  # side i: corner i -> corner i+1
    side_len = np.hypot(sides[:, 0], sides[:, 1])
    if (side_len < 1e-9).any():
        raise ValueError(f"{_corner_name(spec, int(np.argmin(side_len)))} and the next coincide")
    side_dir = sides / side_len[:, None]
    turn, tangent = np.zeros(n), np.zeros(n)
    for i in range(n):
        u, v = side_dir[i - 1], side_dir[i]
        turn[i] = math.atan2(u[0] * v[1] - u[1] * v[0], float(u @ v))
        r = spec.corners[i].radius_m
        if abs(turn[i]) < 1e-6 or abs(turn[i]) > math.pi - 1e-3:
            raise ValueError(
                f"{_corner_name(spec, i)} turns {math.degrees(turn[i]):.1f} deg; "
                "a corner must turn, and by less than 180 deg"
            )
        if r < spec.road_width_m:
            raise ValueError(
                f"{_corner_name(spec, i)}: radius {r:g} m is below the road width "
                f"{spec.road_width_m:g} m"
            )
        tangent[i] = r * math.tan(abs(turn[i]) / 2)
    for i in range(n):
        need = tangent[i] + tangent[(i + 1) % n]
        if need > side_len[i] + 1e-6:
            raise ValueError(
                f"fillets of {_corner_name(spec, i)} and {_corner_name(spec, i + 1)} do not fit: "
                f"they need {need:.1f} m of the {side_len[i]:.1f} m side between them "
                "(reduce a radius or lengthen the side)"
            )
    total = float(turn.sum())
    if abs(total + 2 * math.pi) < 1e-6:
        raise ValueError("corners run clockwise; list them counter-clockwise")
    if abs(total - 2 * math.pi) > 1e-6:
        raise ValueError(
            f"corners turn {math.degrees(total):.0f} deg in all, not 360: "
            "the polygon crosses itself"
        )
    segs: list[Segment] = []
    for j in range(n + 1):  # side j's straight, then corner j+1's arc; side 0 split in two
        i = j % n
        a = pts[i] + side_dir[i] * tangent[i]
        straight = side_len[i] - tangent[i] - tangent[(i + 1) % n]
        h = math.atan2(side_dir[i][1], side_dir[i][0])
        if j == 0:
            a, straight = a + side_dir[0] * straight / 2, straight / 2
        elif j == n:
            straight /= 2
        if straight > 1e-9:
            segs.append(Segment(float(a[0]), float(a[1]), h, float(straight), 0.0))
        if j < n:
            k = (i + 1) % n
            b = pts[k] - side_dir[i] * tangent[k]
            r = spec.corners[k].radius_m
            segs.append(
                Segment(
                    float(b[0]), float(b[1]), h, r * abs(turn[k]), math.copysign(1.0 / r, turn[k])
                )
            )
    return tuple(segs)


def check_clearance(spec: TrackSpec) -> None:
    s, pts = _samples(spec, 4.0)
    check_line_clearance(s, pts, spec.road_width_m + _GRASS_M, loop_m=length_m(spec))


def check_line_clearance(
    s_m: np.ndarray, pts: np.ndarray, need_m: float, loop_m: float | None = None
) -> None:
    """Raise ValueError where two parts of a line (points more than _CLEARANCE_WINDOW_M apart
    along it, s_m wrapping at loop_m on a loop) come within need_m of each other."""
    ds = np.abs(s_m[:, None] - s_m[None, :])
    if loop_m is not None:
        ds = np.minimum(ds, loop_m - ds)
    dist = np.hypot(pts[:, None, 0] - pts[None, :, 0], pts[:, None, 1] - pts[None, :, 1])
    bad = np.argwhere((ds > _CLEARANCE_WINDOW_M) & (dist < need_m))
    if len(bad):
        i, j = bad[0]
        raise ValueError(
            f"the track passes within {dist[i, j]:.1f} m of itself (need {need_m:g} m) "
            f"near ({pts[i][0]:.0f}, {pts[i][1]:.0f}) and "
            f"({pts[j][0]:.0f}, {pts[j][1]:.0f})"
        )


# ---------------------------------------------------------------- derived geometry


@lru_cache(maxsize=64)
def length_m(spec: TrackSpec) -> float:
    return float(sum(g.length_m for g in geometry(spec)))


def min_radius_m(spec: TrackSpec) -> float:
    return min(c.radius_m for c in spec.corners)


def _samples(spec: TrackSpec, spacing_m: float) -> tuple[np.ndarray, np.ndarray]:
    return sample_segments(geometry(spec), spacing_m)


def sample_segments(
    segments: tuple[Segment, ...], spacing_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """(s_m, points) from s = 0, at most spacing_m apart, segment starts included, no end."""
    s_all, p_all, s0 = [], [], 0.0
    for g in segments:
        n = max(1, math.ceil(g.length_m / spacing_m - 1e-9))
        s = np.arange(n) * (g.length_m / n)
        s_all.append(s0 + s)
        p_all.append(g.point(s))
        s0 += g.length_m
    return np.concatenate(s_all), np.concatenate(p_all)


def centreline(spec: TrackSpec, spacing_m: float = 1.0) -> np.ndarray:
    """N x 2 points of the closed centreline from s = 0, <= spacing_m apart, end not repeated."""
    return _samples(spec, spacing_m)[1]


def point_at(spec: TrackSpec, s_m: float) -> np.ndarray:
    return point_on(geometry(spec), s_m % length_m(spec))


def point_on(segments: tuple[Segment, ...], s_m: float) -> np.ndarray:
    """The point at arc length s_m (0 <= s_m <= the total) along consecutive segments."""
    s = s_m
    for g in segments:
        if s <= g.length_m:
            return g.point(s)
        s -= g.length_m
    return segments[-1].point(segments[-1].length_m)


def project(spec: TrackSpec, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Frenet (s_m, d_m) of points against the exact spec centreline; d positive LEFT."""
    p = np.atleast_2d(np.asarray(points, dtype=float))
    best = np.full(len(p), np.inf)
    s_out, d_out, s0 = np.zeros(len(p)), np.zeros(len(p)), 0.0
    for g in geometry(spec):
        h0, k = g.heading0_rad, g.curvature_1pm
        t0 = np.array([math.cos(h0), math.sin(h0)])
        p0 = np.array([g.x0_m, g.y0_m])
        if k == 0.0:
            s = np.clip((p - p0) @ t0, 0.0, g.length_m)
        else:
            c = p0 + np.array([-t0[1], t0[0]]) / k  # arc centre, on the left for k > 0
            phi = np.arctan2(p[:, 1] - c[1], p[:, 0] - c[0]) - math.atan2(
                p0[1] - c[1], p0[0] - c[0]
            )
            dphi = np.mod(np.sign(k) * phi + math.pi, 2 * math.pi) - math.pi
            s = np.clip(dphi / abs(k), 0.0, g.length_m)
        off = p - g.point(s)
        h = h0 + k * s
        dist = np.hypot(off[:, 0], off[:, 1])
        better = dist < best
        best = np.where(better, dist, best)
        s_out = np.where(better, s0 + s, s_out)
        d_out = np.where(better, np.cos(h) * off[:, 1] - np.sin(h) * off[:, 0], d_out)
        s0 += g.length_m
    return s_out, d_out
