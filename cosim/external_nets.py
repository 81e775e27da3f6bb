"""Networks made elsewhere: OpenStreetMap-format highways, converted the way users convert OSM.

The roads are fictional but drawn as OSM mappers draw them: one-way `highway=motorway` ways along
the carriageway's middle, split where their tags change (`lanes=3` -> `lanes=4`), curves as many
nodes (one every 8-30 m), `highway=motorway_link` ramps with `lanes=1` that share their first or
last node with the motorway (at the gore, already at an angle), and a local `highway=primary`
road cut where the extract ends, as real extracts are. Coordinates are WGS84 near real places.
Nothing sets lane widths: netconvert's OSM importer and its default typemap decide them, so these
nets check that nothing downstream assumes 4 m lanes.

A road is described compactly as pieces in driving order, ("S", length_m) for a straight and
("A", radius_m, turn_deg) for a circular arc (turn > 0 bends left), in a local east/north frame
in metres around an origin (lat, lon).

Build: `python -m cosim.external_nets` writes sumo_nets/external/{name}.osm, {name}.net.xml and
{name}.png (cosim's Road over the net's lanes); see sumo_nets/external/README.md.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

OUT_DIR = Path(__file__).resolve().parent.parent / "sumo_nets" / "external"
NAMES = ("highway_loop", "highway_section")
# What the SUMO docs and osmWebWizard use for OSM imports; why each: the README's table.
NETCONVERT_OPTIONS = (
    "--geometry.remove",
    "--ramps.guess",
    "--junctions.join",
    "--roundabouts.guess",
    "--remove-edges.isolated",
    "--keep-edges.by-vclass",
    "passenger",
    "--osm.lane-access",
    "--output.street-names",
    "--output.original-names",
    "--tls.discard-simple",
    "--tls.join",
)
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
        root = ET.Element("osm", version="0.6", generator="cosim.external_nets")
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


MOTORWAY = {"highway": "motorway", "oneway": "yes", "surface": "asphalt"}
LINK = {"highway": "motorway_link", "oneway": "yes", "lanes": "1", "surface": "asphalt"}
LOCAL = {"highway": "primary", "lanes": "2", "maxspeed": "70", "surface": "asphalt"}


# ---------------------------------------------------------------- the two highways
def highway_loop() -> OsmDoc:
    """A one-way motorway ring near Hannover: ~4.6 km counter-clockwise, 3 lanes, 100 km/h,
    radii 380-480 m. On the 790 m south straight, a half interchange with a local road 170 m
    outside: an off-ramp, and 500 m on an on-ramp whose lane runs on as a 4th lane (`lanes=4`)
    for 500 m into the next curve before it ends (`lanes=3`). Ramps: radii 300 m and 110 m."""
    doc = OsmDoc(52.4210, 9.7560)
    ring = rounded_polygon(
        [(0, 0, 450), (1500, 0, 420), (1600, 800, 380), (500, 1200, 480), (-200, 700, 400)]
    )
    s_off, s_on, s_drop = 150.0, 650.0, 1150.0
    to_off, to_on, to_drop, rest = split(ring, [s_off, s_on, s_drop])
    tags = {**MOTORWAY, "name": "Nordring", "ref": "A 399", "maxspeed": "100"}
    doc.way(rest + to_off[1:], **tags, lanes="3")  # from the lane drop round to the off-ramp
    doc.way(to_on, **tags, lanes="3")
    doc.way(to_drop, **tags, lanes="4")
    south = (to_off[-1][0], to_off[-1][1] - 170.0)  # a point on the local road
    off = doc.way(
        off_ramp(to_on, [("S", 40), ("A", 300, -22), ("A", 110, -60)], south),
        **LINK,
        maxspeed="60",
        destination="Langenhagen",
    )
    on = doc.way(
        on_ramp(to_drop, [("A", 110, -60), ("A", 300, -22), ("S", 40)], south),
        **LINK,
        maxspeed="80",
    )
    west, east = (off[-1][0] - 450, off[-1][1]), (on[0][0] + 450, on[0][1])
    doc.way([west, off[-1], on[0], east], **LOCAL, name="Walsroder Straße")
    return doc


def highway_section() -> OsmDoc:
    """An open one-way motorway near Munich: ~2.5 km, 2 lanes, 120 km/h, radii 650-1200 m, with
    a half diamond on a 900 m straight: an off-ramp 380 m before a bridge that carries a local
    road over the motorway, an on-ramp 380 m after it (ramp radii 250 m)."""
    doc = OsmDoc(48.3020, 11.6550)
    main = Line.trace(
        (0.0, 0.0, math.radians(20)),
        [
            ("S", 300),
            ("A", 900, 18),
            ("S", 900),
            ("A", 650, -30),
            ("S", 250),
            ("A", 1200, 12),
            ("S", 200),
        ],
    ).xy
    s_bridge = 300 + 900 * math.radians(18) + 450  # the middle of the 900 m straight
    before, between, after = split(main, [s_bridge - 380, s_bridge + 380])
    tags = {**MOTORWAY, "ref": "A 92", "maxspeed": "120", "lanes": "2"}
    for piece in (before, between, after):
        doc.way(piece, **tags)
    cut = split(main, [s_bridge])[1][:2]
    bx, by = cut[0]
    h = math.atan2(cut[1][1] - by, cut[1][0] - bx)

    def across(d_m: float) -> tuple[float, float]:  # on the local road, d_m left of the motorway
        return bx - d_m * math.sin(h), by + d_m * math.cos(h)

    off = doc.way(
        off_ramp(between, [("S", 40), ("A", 250, -12), ("S", 120), ("A", 250, 20)], (bx, by)),
        **LINK,
        maxspeed="80",
    )
    doc.way(
        on_ramp(after, [("A", 250, 20), ("S", 120), ("A", 250, -12), ("S", 40)], off[-1]),
        **LINK,
        maxspeed="80",
    )
    local = {**LOCAL, "name": "Freisinger Straße"}
    doc.way([across(-600), off[-1], across(-30)], **local)
    doc.way([across(-30), across(30)], **local, bridge="yes", layer="1")
    doc.way([across(30), across(600)], **local)
    return doc


BUILDERS = {"highway_loop": highway_loop, "highway_section": highway_section}


# ---------------------------------------------------------------- conversion
def netconvert_command(osm_name: str, net_name: str) -> list[str]:
    import sumolib

    return [
        sumolib.checkBinary("netconvert"),
        "--osm-files",
        osm_name,
        *NETCONVERT_OPTIONS,
        "-o",
        net_name,
    ]


def sumo_env() -> dict[str, str]:
    """The environment with SUMO_HOME set, as SUMO's install instructions ask: netconvert then
    reads the typemap and PROJ's database (UTM) from the installed data, not built-in copies."""
    import sumo

    return {**os.environ, "SUMO_HOME": os.environ.get("SUMO_HOME", sumo.SUMO_HOME)}


def build(name: str, out_dir: Path = OUT_DIR) -> Path:
    """Write {name}.osm and convert it to {name}.net.xml in out_dir; returns the net's path."""
    out_dir.mkdir(parents=True, exist_ok=True)
    BUILDERS[name]().write(out_dir / f"{name}.osm")
    # Relative names, run in out_dir: the net's header then names no machine's paths.
    cmd = netconvert_command(f"{name}.osm", f"{name}.net.xml")
    done = subprocess.run(cmd, cwd=out_dir, capture_output=True, text=True, env=sumo_env())
    if done.returncode != 0:
        raise RuntimeError(f"netconvert failed on {name}.osm:\n{done.stderr}")
    return out_dir / f"{name}.net.xml"


def main_line(net_path: Path) -> tuple[str, ...]:
    """The motorway's edges in driving order, from its upstream end to its downstream end."""
    import sumolib

    net = sumolib.net.readNet(str(net_path))
    motorway = [e for e in net.getEdges() if e.getType() == "highway.motorway"]
    ids = {e.getID() for e in motorway}
    first = [e for e in motorway if not any(i.getID() in ids for i in e.getIncoming())]
    if len(first) != 1:
        raise ValueError(f"{net_path}: no single upstream end of the motorway ({len(first)})")
    route = [first[0]]
    while nxt := [e for e in route[-1].getOutgoing() if e.getID() in ids]:
        route.append(nxt[0])
    return tuple(e.getID() for e in route)


# ---------------------------------------------------------------- the check figure
def plot_net(net_path: Path, route: tuple[str, ...] = ()) -> Path:
    """{name}.png beside the net: every lane of the net (grey, true width), and over it cosim's
    Road on `route` (or its found loop): centreline (red) and lane borders (blue); the overview
    and zooms on each place where the route's lane count changes."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import sumolib

    from cosim.road import Road

    net = sumolib.net.readNet(str(net_path), withInternal=True)
    road = Road.from_net(net_path, route)
    lanes = [ln for e in net.getEdges(withInternal=True) for ln in e.getLanes()]
    s = np.arange(len(road.xy)) * road.ds_m
    count = road.lane_count
    changes = np.flatnonzero(np.diff(count)) * road.ds_m
    if road.closed and count[-1] != count[0]:
        changes = np.append(changes, road.length_m - road.ds_m)  # where the loop wraps
    fig = plt.figure(figsize=(4.5 * len(changes), 10), constrained_layout=True)
    grid = fig.add_gridspec(2, len(changes), height_ratios=(1.3, 1))
    axes = [fig.add_subplot(grid[0, :])]
    axes += [fig.add_subplot(grid[1, k]) for k in range(len(changes))]
    for k, ax in enumerate(axes):
        for lane in lanes:
            ax.fill(
                *_outline(np.asarray(lane.getShape()), lane.getWidth()).T,
                color="0.85",
                ec="0.6",
                lw=0.3,
                zorder=1,
            )
        borders = [road.left_border_m, road.right_border_m]
        borders += [
            road.lane_offsets_m[:, j] + road.lane_widths_m[:, j] / 2
            for j in range(road.lane_offsets_m.shape[1] - 1)
        ]
        for j, d in enumerate(borders):
            ax.plot(
                *road.point(s, d).T,
                color="tab:blue",
                lw=0.7,
                zorder=3,
                label="Road: lane borders" if j == 0 else None,
            )
        ax.plot(*road.xy.T, color="tab:red", lw=0.9, zorder=4, label="Road: centreline")
        ax.set_aspect("equal")
        if k == 0:
            ax.fill([], [], color="0.85", ec="0.6", label="net: lanes (incl. junctions)")
            ax.legend(loc="upper right")
            ax.set_title(
                f"{net_path.name}: cosim Road {road.length_m:.0f} m, "
                f"{'closed loop' if road.closed else 'open route'}, "
                f"{len(road.edges)} edges; x, y in m (UTM, offset)"
            )
            continue
        x, y = road.point(changes[k - 1])
        ax.set_xlim(x - 30, x + 30)
        ax.set_ylim(y - 30, y + 30)
        before, after = (road.lane_count[int(road.index(changes[k - 1] + ds))] for ds in (0, 2))
        ax.set_title(f"s = {changes[k - 1]:.0f} m: {before} -> {after} lanes")
    path = net_path.with_suffix("").with_suffix(".png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _outline(xy: np.ndarray, width_m: float) -> np.ndarray:
    """The polygon a lane of this centre polyline and width covers."""
    tangent = np.gradient(xy, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True) + 1e-12
    normal = np.stack([-tangent[:, 1], tangent[:, 0]], axis=1) * width_m / 2
    return np.vstack([xy + normal, (xy - normal)[::-1]])


def main() -> None:
    for name in NAMES:
        net = build(name)
        print(f"wrote {net}")
        route = () if name == "highway_loop" else main_line(net)
        print(f"wrote {plot_net(net, route)}")


if __name__ == "__main__":
    sys.exit(main())
