"""Networks made elsewhere: OpenStreetMap-format highways, converted the way users convert OSM.

The roads are fictional but drawn as OSM mappers draw them: one-way `highway=motorway` ways along
the carriageway's middle, split where their tags change (`lanes=3` -> `lanes=4`), curves as many
nodes (one every 8-30 m), `highway=motorway_link` ramps with `lanes=1` that share their first or
last node with the motorway (at the gore, already at an angle), and a local `highway=primary`
road cut where the extract ends, as real extracts are. Coordinates are WGS84 near real places.
Nothing sets lane widths: netconvert's OSM importer and its default typemap decide them, so these
nets check that nothing downstream assumes 4 m lanes.

The roads are drawn with cosim.nets.osm (pieces of straights and arcs in local metres, an
OsmDoc of ways).

Build: `cosim nets external` writes sumo_nets/external/{name}.osm, {name}.net.xml and
{name}.png (cosim's Road over the net's lanes); see sumo_nets/external/README.md.
"""

from __future__ import annotations

import math
import os
import subprocess
from pathlib import Path

import numpy as np

from cosim.nets.osm import (
    Line,
    OsmDoc,
    off_ramp,
    on_ramp,
    rounded_polygon,
    split,
)
from cosim.paths import NETS_DIR
from cosim.road.build import road_from_net

OUT_DIR = NETS_DIR / "external"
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

    net = sumolib.net.readNet(str(net_path), withInternal=True)
    road = road_from_net(net_path, route)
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


def build_all(out_dir: Path = OUT_DIR) -> list[Path]:
    """Every external network with its figure; returns the written paths."""
    written = []
    for name in NAMES:
        net = build(name, out_dir)
        route = () if name == "highway_loop" else main_line(net)
        written += [net, plot_net(net, route)]
    return written
