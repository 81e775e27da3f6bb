"""Drawing roads as OSM mappers do: polylines in local metres, and the OSM file they become.

A road is described compactly as pieces in driving order, ("S", length_m) for a straight and
("A", radius_m, turn_deg) for a circular arc (turn > 0 bends left), in a local east/north frame
in metres around an origin (lat, lon). Curves get as many nodes as a mapper would put (one every
8-30 m); `OsmDoc` turns the polylines into OSM ways with WGS84 nodes shared by position.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

_SAG_M = 0.1  # chord-to-arc sagitta between nodes on curves (OSM traces are ~0.5 m accurate)
_MAX_NODE_GAP_M = 30.0  # longest chord on a curve
# Mappers put a ramp's first (last) node at the gore, where it is already a lane off the
# motorway's middle: the link leaves (joins) at this angle, not tangentially.
_GORE_DEG = 8.0
_WGS84_A_M = 6378137.0
_WGS84_E2 = 6.69437999014e-3

Pose = tuple[float, float, float]  # x_m, y_m, heading_rad (counter-clockwise from east)
Piece = tuple  # ("S", length_m) or ("A", radius_m, turn_deg)


# ---------------------------------------------------------------- plane geometry (metres)
@dataclass
class Line:
    """A polyline in the local east/north frame (metres) and the heading at its end."""

    xy: list[tuple[float, float]]
    heading_rad: float

    @staticmethod
    def trace(pose: Pose, pieces: list[Piece]) -> Line:
        line = Line([(pose[0], pose[1])], pose[2])
        for piece in pieces:
            if piece[0] == "S":
                line.straight(piece[1])
            else:
                line.arc(piece[1], piece[2])
        return line

    def straight(self, length_m: float) -> Line:
        x, y = self.xy[-1]
        h = self.heading_rad
        self.xy.append((x + length_m * math.cos(h), y + length_m * math.sin(h)))
        return self

    def straight_to(self, point: tuple[float, float]) -> Line:
        """A straight up to the line through `point` square to the current heading."""
        x, y = self.xy[-1]
        h = self.heading_rad
        return self.straight((point[0] - x) * math.cos(h) + (point[1] - y) * math.sin(h))

    def arc(self, radius_m: float, turn_deg: float) -> Line:
        """A circular arc with nodes as dense as a mapper would put them."""
        turn = math.radians(turn_deg)
        step = min(_MAX_NODE_GAP_M, math.sqrt(8 * radius_m * _SAG_M))
        n = max(1, math.ceil(radius_m * abs(turn) / step))
        x, y = self.xy[-1]
        h0 = self.heading_rad
        side = math.copysign(1.0, turn)
        cx, cy = x - side * radius_m * math.sin(h0), y + side * radius_m * math.cos(h0)
        for k in range(1, n + 1):
            h = h0 + turn * k / n
            self.xy.append((cx + side * radius_m * math.sin(h), cy - side * radius_m * math.cos(h)))
        self.heading_rad = h0 + turn
        return self


def off_ramp(main: list[tuple[float, float]], pieces: list[Piece], to: tuple[float, float]):
    """A link leaving `main` at its first node (the gore) by `pieces`, then straight on up to
    the road through `to` that it meets square."""
    return Line.trace(_gore(main[0], main[1], -_GORE_DEG), pieces).straight_to(to).xy


def on_ramp(main: list[tuple[float, float]], pieces: list[Piece], frm: tuple[float, float]):
    """A link that joins `main` at its first node after `pieces` (in driving order), starting
    square off the road through `frm`: traced backwards from the gore, then reversed."""
    back = [(p[0], p[1]) if p[0] == "S" else ("A", p[1], -p[2]) for p in reversed(pieces)]
    x, y, h = _gore(main[0], main[1], _GORE_DEG)
    return Line.trace((x, y, h + math.pi), back).straight_to(frm).xy[::-1]


def _gore(a: tuple[float, float], b: tuple[float, float], deg: float) -> Pose:
    return a[0], a[1], math.atan2(b[1] - a[1], b[0] - a[0]) + math.radians(deg)


def rounded_polygon(corners: list[tuple[float, float, float]]) -> list[tuple[float, float]]:
    """A closed ring through a counter-clockwise polygon of (x, y, radius) corners, each rounded
    by a circular arc tangent to both sides; it starts and ends where corner 0's arc ends."""
    c = np.asarray(corners, dtype=float)
    n = len(c)
    sides = np.roll(c[:, :2], -1, axis=0) - c[:, :2]  # side k: corner k -> corner k+1
    heading = np.arctan2(sides[:, 1], sides[:, 0])
    turn = np.angle(np.exp(1j * (heading - np.roll(heading, 1))))  # at corner k
    tangent = c[:, 2] * np.tan(np.abs(turn) / 2)
    side_len = np.hypot(*sides.T)
    line = Line([tuple(c[0, :2] + sides[0] / side_len[0] * tangent[0])], float(heading[0]))
    for k in range(1, n + 1):
        straight = side_len[k - 1] - tangent[k - 1] - tangent[k % n]
        assert straight > 0, f"corners {k - 1} and {k % n}: their arcs do not fit"
        line.straight(straight).arc(c[k % n, 2], math.degrees(turn[k % n]))
    line.xy[-1] = line.xy[0]  # close on the very node (the arc ends there up to rounding)
    return line.xy


def split(
    line: list[tuple[float, float]], cuts_m: list[float], snap_m: float = 15.0
) -> list[list[tuple[float, float]]]:
    """The polyline cut into consecutive pieces at the given arc lengths: at an existing node
    within snap_m (mappers split ways at nodes), else at a node inserted there."""
    pts = [tuple(map(float, p)) for p in line]
    seg = [math.dist(a, b) for a, b in zip(pts, pts[1:])]
    nodes = list(zip(np.concatenate([[0.0], np.cumsum(seg)]).tolist(), pts))  # (s, xy)

    def nearest(s: float) -> int:
        return min(range(len(nodes)), key=lambda i: abs(nodes[i][0] - s))

    for s in cuts_m:
        if abs(nodes[nearest(s)][0] - s) > snap_m:
            i = next(i for i, (c, _) in enumerate(nodes) if c > s)
            (sa, a), (sb, b) = nodes[i - 1], nodes[i]
            t = (s - sa) / (sb - sa)
            nodes.insert(i, (s, (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))))
    bounds = [0, *sorted(nearest(s) for s in cuts_m), len(nodes) - 1]
    return [[xy for _, xy in nodes[i : j + 1]] for i, j in zip(bounds, bounds[1:])]


def min_radius_m(xy: list[tuple[float, float]]) -> float:
    """Smallest circumradius of three consecutive nodes: the tightest curve a way draws."""
    p = np.asarray(xy)
    a, b, c = p[:-2], p[1:-1], p[2:]
    ab, bc, ca = (np.hypot(*(q - r).T) for q, r in ((a, b), (b, c), (c, a)))
    cross = np.abs((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])
    with np.errstate(divide="ignore"):
        return float(np.min(ab * bc * ca / (2 * cross))) if len(p) > 2 else math.inf


# ---------------------------------------------------------------- OSM document
@dataclass
class OsmDoc:
    """Nodes (shared by position, to the centimetre) and ways of one OSM file."""

    lat0: float
    lon0: float
    nodes: dict[tuple[int, int], int] = field(default_factory=dict)  # cm-rounded xy -> node id
    coords: dict[int, tuple[float, float]] = field(default_factory=dict)  # id -> (lat, lon)
    ways: list[tuple[int, list[int], dict[str, str]]] = field(default_factory=list)
    next_node: int = 4_100_000_001
    next_way: int = 410_000_001

    def node(self, x: float, y: float) -> int:
        key = (round(x * 100), round(y * 100))
        if key not in self.nodes:
            self.nodes[key] = self.next_node
            self.coords[self.next_node] = self.latlon(x, y)
            self.next_node += 1
        return self.nodes[key]

    def latlon(self, x: float, y: float) -> tuple[float, float]:
        """Local east/north metres -> WGS84 degrees (the ellipsoid's radii at the origin)."""
        phi = math.radians(self.lat0)
        w = 1 - _WGS84_E2 * math.sin(phi) ** 2
        meridian = _WGS84_A_M * (1 - _WGS84_E2) / w**1.5
        normal = _WGS84_A_M / math.sqrt(w)
        return (
            self.lat0 + math.degrees(y / meridian),
            self.lon0 + math.degrees(x / (normal * math.cos(phi))),
        )

    def way(self, xy: list[tuple[float, float]], **tags: str) -> list[tuple[float, float]]:
        ids = [self.node(x, y) for x, y in xy]
        ids = [n for k, n in enumerate(ids) if k == 0 or n != ids[k - 1]]
        self.ways.append((self.next_way, ids, tags))
        self.next_way += 1
        return xy

    def write(self, path: Path) -> Path:
        lats = [c[0] for c in self.coords.values()]
        lons = [c[1] for c in self.coords.values()]
        root = ET.Element("osm", version="0.6", generator="cosim.nets.external")
        ET.SubElement(
            root,
            "bounds",
            minlat=f"{min(lats):.7f}",
            minlon=f"{min(lons):.7f}",
            maxlat=f"{max(lats):.7f}",
            maxlon=f"{max(lons):.7f}",
        )
        for nid, (lat, lon) in self.coords.items():
            ET.SubElement(
                root, "node", id=str(nid), version="1", lat=f"{lat:.7f}", lon=f"{lon:.7f}"
            )
        for wid, ids, tags in self.ways:
            way = ET.SubElement(root, "way", id=str(wid), version="1")
            for nid in ids:
                ET.SubElement(way, "nd", ref=str(nid))
            for key, value in tags.items():
                ET.SubElement(way, "tag", k=key, v=value)
        ET.indent(root)
        text = ET.tostring(root, encoding="unicode")
        path.write_text(f'<?xml version="1.0" encoding="UTF-8"?>\n{text}\n', encoding="utf-8")
        return path
