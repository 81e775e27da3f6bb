"""Seeded road plans for the procedural networks: the line, its nodes and its lane layout.

`draw_plan(seed, role)` draws one network's plan; cosim.nets.random writes it as plain XML and
runs netconvert. The reference line (cosim.nets.random_line) is the carriageway's LEFT edge: the
nets use SUMO's spreadType "right" (lanes lie right of the edge shape), so a lane added or
dropped on the right leaves the other lanes where they are, while SUMO renumbers them from the
right (lane 0 is the rightmost). Layouts change only at nodes, and nodes sit on straights, at
least _EVENT_MARGIN_M from a curve except the steps of a taper, so every bend lies inside one
edge of one layout and cosim's Road follows the carriageway's middle (its 60 m taper) on a
straight. A lane added or dropped tapers: lane 0 widens from nothing (narrows to nothing) in
steps of ~20 m, as netconvert cannot vary a lane's width along an edge.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cosim.nets.geometry import _GRASS_M, Segment, check_line_clearance, sample_segments
from cosim.nets.netconvert import _MIN_EDGE_M, _NODE_MARGIN_M
from cosim.nets.random_line import Draws, has_s_bend, loop_line, open_line

GENERATOR_VERSION = "1"  # in every net's params: bump when the plans drawn change
ROLES = ("train", "eval")
# Each role draws from its own stream, keyed by the role, so no training seed gives an
# evaluation network (SeedSequence entropy [key, seed]; the keys are b"train" and b"eval").
ROLE_KEYS = {"train": 0x747261696E, "eval": 0x6576616C}
LANE_COUNTS = (2, 3, 4)
WIDTH_RANGE_M = (3.0, 4.0)
SPEED_LIMIT_KMH = 80.0  # as the shipped tracks: the Host's cap is 74 km/h
TAPER_RANGE_M = (60.0, 120.0)
_TAPER_STEP_M = 20.0
_EVENT_MARGIN_M = 40.0  # m from a change of layout to the nearest curve: the Road's taper +-30 m
_NODE_PITCH_M = 250.0  # m, about one node per this much of a long straight
_MAX_TRIES = 400
_STEP = {"merge_lane": 1, "added_lane": 1, "lane_drop": -1}


@dataclass(frozen=True)
class EdgeLayout:
    lanes: int
    width_m: float  # every lane's but the rightmost's
    right_width_m: float  # lane 0's: width_m, or less in a taper

    @property
    def road_width_m(self) -> float:
        return (self.lanes - 1) * self.width_m + self.right_width_m

    def centre_m(self, lane: int) -> float:
        """How far right of the left edge lane `lane`'s centre lies (0 = the rightmost)."""
        if lane == 0:
            return self.road_width_m - self.right_width_m / 2
        return (self.lanes - lane - 0.5) * self.width_m


@dataclass(frozen=True)
class LaneInterval:
    """A lane added on the right at start_m that ends at end_m ("merge_lane"; "added_lane"
    where it runs to the end of an open section), or the right lane ending at start_m and
    added back at end_m ("lane_drop"; not where end_m is the end). Each change tapers."""

    kind: str
    start_m: float  # along the reference line
    end_m: float
    taper_start_m: float
    taper_end_m: float  # 0: end_m is the end of an open section


@dataclass(frozen=True)
class RoadPlan:
    seed: int
    role: str
    closed: bool
    segments: tuple[Segment, ...]  # the reference line (the left edge), in driving order
    splits_m: tuple[float, ...]  # node n_i at s = splits_m[i] along it; n0 at 0
    edges: tuple[EdgeLayout, ...]  # e_i from n_i to n_{i+1} (the loop's last back to n0)
    intervals: tuple[LaneInterval, ...]

    @property
    def length_m(self) -> float:
        return float(sum(g.length_m for g in self.segments))

    def edge_at(self, s_m: float) -> int:
        return int(np.searchsorted(self.splits_m, s_m, side="right")) - 1

    def changes(self) -> list[tuple[int, str, EdgeLayout, EdgeLayout]]:
        """(node, kind, layout before, after) where the lane count ("lane_added",
        "lane_dropped") or the lanes' width ("width") changes; not a taper's steps."""
        out = []
        for i in range(1, len(self.edges)):
            a, b = self.edges[i - 1], self.edges[i]
            if a.lanes != b.lanes:
                out.append((i, "lane_added" if b.lanes > a.lanes else "lane_dropped", a, b))
            elif a.width_m != b.width_m:
                out.append((i, "width", a, b))
        return out

    def taper_m(self, node: int) -> float:
        """The taper of the lane that appears or ends at this node."""
        s = self.splits_m[node]
        for iv in self.intervals:
            for at, taper in ((iv.start_m, iv.taper_start_m), (iv.end_m, iv.taper_end_m)):
                if abs(at - s) < 0.01:
                    return taper
        return 0.0

    def bend_radii_m(self) -> list[float]:
        """Signed radius of each bend's carriageway middle (+ left), in driving order."""
        out, s = [], 0.0
        for g in self.segments:
            if g.curvature_1pm:
                half = self.edges[self.edge_at(s + g.length_m / 2)].road_width_m / 2
                # The left edge is the inside of a left bend, the outside of a right one.
                out.append(1.0 / g.curvature_1pm + half)
            s += g.length_m
        return out

    def min_radius_m(self) -> float:
        return min((abs(r) for r in self.bend_radii_m()), default=math.inf)

    def features(self) -> tuple[str, ...]:
        found = {"loop" if self.closed else "open"} | {iv.kind for iv in self.intervals}
        kinds = {kind for _, kind, _, _ in self.changes()}
        found |= kinds - {"width"} | ({"width_change"} if "width" in kinds else set())
        if any(r < 0 for r in self.bend_radii_m()):
            found.add("right_bend")
        if self.min_radius_m() < 150.0:
            found.add("tight_bend")
        if has_s_bend(self.segments):
            found.add("s_bend")
        return tuple(sorted(found))

    def middle(self, spacing_m: float = 4.0) -> tuple[np.ndarray, np.ndarray]:
        """(s_m along the reference line, points) of the carriageway's middle, no taper."""
        s, pts = sample_segments(self.segments, spacing_m)
        heading, start = np.empty(len(s)), 0.0
        for g in self.segments:
            inside = (s >= start) & (s < start + g.length_m)
            heading[inside] = g.heading0_rad + g.curvature_1pm * (s[inside] - start)
            start += g.length_m
        idx = np.searchsorted(self.splits_m, s, side="right") - 1
        half = np.array([e.road_width_m / 2 for e in self.edges])[idx]
        right = np.stack([np.sin(heading), -np.cos(heading)], axis=1)
        return s, pts + right * half[:, None]


def draw_plan(seed: int, role: str = "train") -> RoadPlan:
    """One network's plan from (seed, role); the same pair always gives the same plan."""
    if role not in ROLES:
        raise ValueError(f"role {role!r} is not one of {ROLES}")
    r = Draws([ROLE_KEYS[role], seed])
    closed = r.u() < 0.5
    lanes = r.pick(LANE_COUNTS, (0.25, 0.45, 0.3))
    width = round(WIDTH_RANGE_M[0] + 0.05 * r.int(0, 20), 2)
    base = EdgeLayout(lanes, width, width)
    for _ in range(_MAX_TRIES):
        try:
            line = loop_line if closed else open_line
            segments = line(r, base.road_width_m)
            plan = RoadPlan(seed, role, closed, segments, *_lane_plan(r, segments, closed, base))
            s, mid = plan.middle()
            need = max(e.road_width_m for e in plan.edges) + _GRASS_M
            check_line_clearance(s, mid, need, plan.length_m if closed else None)
            return plan
        except ValueError:
            continue
    raise RuntimeError(f"no valid plan for seed {seed} ({role}) in {_MAX_TRIES} draws")


def _node_sites(segments: tuple[Segment, ...]) -> list[tuple[float, float, float]]:
    """(s, room from, room to) of every place for a node, n0's excepted: along each straight
    at least _EVENT_MARGIN_M from its ends, about one per _NODE_PITCH_M, _MIN_EDGE_M apart and
    from n0; the room is the straight less netconvert's margin, for the steps of a taper."""
    total = sum(g.length_m for g in segments)
    sites, start = [], 0.0
    for g in segments:
        lo, hi = start + _EVENT_MARGIN_M, start + g.length_m - _EVENT_MARGIN_M
        if g.curvature_1pm == 0.0 and hi >= lo:
            k = 1 + int((hi - lo) / _NODE_PITCH_M)
            room = (start + _NODE_MARGIN_M, start + g.length_m - _NODE_MARGIN_M)
            for j in range(k):
                s = lo + (hi - lo) * (j + 0.5) / k
                last = sites[-1][0] if sites else 0.0
                if s - last >= _MIN_EDGE_M and total - s >= _MIN_EDGE_M:
                    sites.append((float(s), *room))
        start += g.length_m
    if len(sites) < 2:
        raise ValueError("too few straights for nodes")
    return sites


def _lane_count(base: EdgeLayout, intervals: list[LaneInterval], s: float) -> int:
    return base.lanes + sum(_STEP[iv.kind] for iv in intervals if iv.start_m <= s < iv.end_m)


def _lane_plan(
    r: Draws, segments: tuple[Segment, ...], closed: bool, base: EdgeLayout
) -> tuple[tuple[float, ...], tuple[EdgeLayout, ...], tuple[LaneInterval, ...]]:
    """(node positions, edge layouts, lane intervals): intervals of changes between node sites
    (on an open section possibly to its end), up to two of lanes (LaneInterval) and two of
    width, 0.1-0.2 m (the lanes' centres then step sideways by up to (lanes - 1/2) times that:
    a SUMO lane has one width). A loop is back to its base layout before n0."""
    total = sum(g.length_m for g in segments)
    sites = _node_sites(segments)
    used: list[tuple[float, float]] = []  # spans taken by tapers and width changes, m
    intervals: list[LaneInterval] = []
    widths: list[tuple[float, float, float]] = []  # (from m, to m, change m)

    def clear(a: float, b: float) -> bool:
        return all(b + 10.0 < u0 or a - 10.0 > u1 for u0, u1 in used)

    def site() -> tuple[float, float, float]:
        return sites[r.int(0, len(sites) - 1)]

    for _ in range(r.pick((0, 1, 2), (0.3, 0.4, 0.3))):
        up = r.u() < 0.55  # a merge lane, else a lane drop
        for _ in range(30):
            (a, lo_a, hi_a), (b, lo_b, hi_b) = site(), site()
            ta, tb = r.u(*TAPER_RANGE_M), r.u(*TAPER_RANGE_M)
            if not closed and r.u() < 0.3:
                b, lo_b, hi_b, tb = total, total, total, 0.0
            span_a = (a, a + ta) if up else (a - ta, a)
            span_b = (b - tb, b) if up else (b, b + tb)
            inside = [lo <= span[0] and span[1] <= hi
                      for span, lo, hi in ((span_a, lo_a, hi_a), (span_b, lo_b, hi_b))]  # fmt: skip
            if not (inside[0] and (inside[1] or b == total)):
                continue
            if b - a < ta + tb + 100.0 or not (clear(*span_a) and clear(*span_b)):
                continue
            kind = "lane_drop" if not up else "merge_lane" if b < total else "added_lane"
            trial = [*intervals, LaneInterval(kind, a, b, ta, tb)]
            counts = [_lane_count(base, trial, s) for s in (0.0, a, *(q for q, _, _ in sites))]
            if LANE_COUNTS[0] <= min(counts) and max(counts) <= LANE_COUNTS[-1]:
                intervals, used = trial, [*used, span_a, span_b]
                break
    for _ in range(r.pick((0, 1, 2), (0.45, 0.35, 0.2))):
        a, b = sorted((site()[0], site()[0]))
        if not closed and r.u() < 0.3:
            b = total
        delta = 0.05 * r.int(2, 4) * r.sign()
        if b - a < 150.0 or not (clear(a, a) and (b == total or clear(b, b))):
            continue
        inside = [base.width_m + sum(d for w0, w1, d in widths if w0 <= s < w1)
                  for s in (a, *(q for q, _, _ in sites if a <= q < b))]  # fmt: skip
        for d in (delta, -delta):
            if (
                WIDTH_RANGE_M[0] - 1e-9
                <= min(inside) + d
                <= max(inside) + d
                <= WIDTH_RANGE_M[1] + 1e-9
            ):
                widths.append((a, b, d))
                used += [(a, a), (b, b)]
                break
    return _edges(base, total, sites, intervals, widths, clear)


def _edges(base, total, sites, intervals, widths, clear):
    """Nodes (every site outside the tapers, the changes of width, each taper's steps) and
    the layout of each edge (at its middle)."""
    nodes = {0.0} | {s for s, _, _ in sites if clear(s, s)}
    nodes |= {s for a, b, _ in widths for s in (a, b) if s < total}
    steps: list[tuple[float, float, float]] = []  # (from m, to m, share of a lane's width)
    for iv in intervals:
        up = iv.kind != "lane_drop"
        for at, taper, grows in ((iv.start_m, iv.taper_start_m, up),
                                 (iv.end_m, iv.taper_end_m, not up)):  # fmt: skip
            if taper == 0.0:
                continue
            n = max(3, round(taper / _TAPER_STEP_M))
            first = at if grows else at - taper
            ends = [first + taper * j / n for j in range(n + 1)]
            nodes |= set(ends)
            for j in range(n):
                share = (j + 1) / (n + 1) if grows else (n - j) / (n + 1)
                steps.append((ends[j], ends[j + 1], share))
    splits = tuple(sorted({round(s, 3) for s in nodes}))
    layouts = []
    for s0, s1 in zip(splits, [*splits[1:], total], strict=True):
        mid = (s0 + s1) / 2
        width = round(base.width_m + sum(d for a, b, d in widths if a <= mid < b), 2)
        share = next((f for a, b, f in steps if a <= mid < b), 1.0)
        lanes = _lane_count(base, intervals, mid)
        layouts.append(EdgeLayout(lanes, width, round(width * share, 2)))
    return splits, tuple(layouts), tuple(intervals)
