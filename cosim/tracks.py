"""Track specs (YAML) -> centreline geometry -> SUMO networks, plus the overview figure.

A spec is a closed polygon of corner points listed COUNTER-CLOCKWISE; every corner is rounded by a
fillet (a circular arc tangent to both adjacent sides) of the given radius, so the loop closes by
construction. Frame: SUMO's network frame (x east, y north, metres); the nets keep it (no offset
normalisation). The loop is driven counter-clockwise with right-hand traffic: lane 0 (SUMO's
rightmost) is the OUTER lane on left-hand bends, lane n-1 the inner one.

s = 0 (the start) is the middle of the straight part of side 0 (corner 0 -> corner 1). Edges e0,
e1, ... follow each other in driving order from there, e_i from node n_i to n_{i+1}; every edge
carries a param cosim.s0_m (the loop arc length at its start) and e0 carries the ordered edge list
(cosim.edges) and the spec hash (cosim.spec_hash). SUMO gives all lanes of an edge the centreline
length, so s = cosim.s0_m + lane position on every lane.

Build: `python -m cosim.tracks` rebuilds every shipped net and sumo_nets/tracks.png.
"""

from __future__ import annotations

import hashlib
import json
import math
import re
import subprocess
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import asdict, dataclass, replace
from functools import lru_cache
from pathlib import Path

import numpy as np
import yaml

NETS_DIR = Path(__file__).resolve().parent.parent / "sumo_nets"
SPECS_DIR = NETS_DIR / "specs"
ROLES = ("train", "test", "external-test")
# Part of every net's hash: bump when the geometry code or the netconvert call changes.
BUILDER_VERSION = "1"
# Why each option: sumo_nets/README.md, "netconvert options".
NETCONVERT_OPTIONS = (
    "--offset.disable-normalization", "true",
    "--no-turnarounds", "true",
    "--no-internal-links", "true",
    "--precision", "3",
)
ARC_SPACING_M = 1.0  # chord error on a 75 m arc: 1.7 mm
_GRASS_M = 20.0  # least gap between carriageway edges of different parts of the loop
_CLEARANCE_WINDOW_M = 60.0  # along-loop separation beyond which points are "different parts"
# Nodes sit this far inside a straight at least: netconvert leaves a ~0.3 m gap between the
# lanes meeting at a node when a curve starts within ~5 m of it (measured; 8 m was clean).
_NODE_MARGIN_M = 15.0
_JOIN_TOL_M = 0.01
_MIN_EDGE_M = 100.0
_KEYS = {"name": str, "role": str, "lanes": int, "lane_width_m": float, "speed_limit_kmh": float,
         "description": str, "corners": list, "variants": list}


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


# ---------------------------------------------------------------- specs


def load_spec(path: str | Path) -> TrackSpec:
    """Read and validate one YAML spec; errors name the file and the key or corner at fault."""
    path = Path(path)
    raw = yaml.safe_load(path.read_text())
    if not isinstance(raw, dict):
        raise ValueError(f"{path}: a track spec must be a mapping")
    unknown = sorted(set(raw) - set(_KEYS))
    missing = sorted(set(_KEYS) - {"variants"} - set(raw))
    if unknown or missing:
        raise ValueError(f"{path}: unknown keys {unknown}, missing keys {missing}")
    for key, typ in _KEYS.items():
        val = raw.get(key, [])
        if isinstance(val, bool) or not isinstance(val, (int, float) if typ is float else typ):
            raise ValueError(f"{path}: {key} must be of type {typ.__name__}, got {val!r}")
    corners = []
    for i, c in enumerate(raw["corners"]):
        if not (isinstance(c, list) and len(c) == 3
                and all(isinstance(v, (int, float)) for v in c)):
            raise ValueError(f"{path}: corners[{i}] must be [x_m, y_m, radius_m], got {c!r}")
        corners.append(Corner(*(float(v) for v in c)))
    spec = TrackSpec(name=raw["name"], role=raw["role"], lanes=raw["lanes"],
                     lane_width_m=float(raw["lane_width_m"]),
                     speed_limit_kmh=float(raw["speed_limit_kmh"]),
                     description=" ".join(raw["description"].split()), corners=tuple(corners),
                     variants=tuple(int(v) for v in raw.get("variants", [])))
    if spec.name != path.name.removesuffix(".yaml"):
        raise ValueError(f"{path}: name {spec.name!r} must match the file name")
    try:
        validate(spec)
    except ValueError as err:
        raise ValueError(f"{path}: {err}") from None
    return spec


def validate(spec: TrackSpec) -> None:
    """Raise ValueError unless the spec describes a clean counter-clockwise loop."""
    if spec.role not in ROLES:
        raise ValueError(f"role {spec.role!r} is not one of {ROLES}")
    if spec.lanes < 1 or any(n < 1 or n == spec.lanes for n in spec.variants):
        raise ValueError(f"lanes {spec.lanes}, variants {list(spec.variants)}: each >= 1, distinct")
    if not (spec.lane_width_m > 0 and spec.speed_limit_kmh > 0):
        raise ValueError("lane_width_m and speed_limit_kmh must be positive")
    geometry(spec)  # fillet, turning and radius checks
    _edge_splits(spec)  # a straight for the start and for the nodes
    _check_clearance(spec)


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
            raise ValueError(f"{_corner_name(spec, i)} turns {math.degrees(turn[i]):.1f} deg; "
                             "a corner must turn, and by less than 180 deg")
        if r < spec.road_width_m:
            raise ValueError(f"{_corner_name(spec, i)}: radius {r:g} m is below the road width "
                             f"{spec.road_width_m:g} m")
        tangent[i] = r * math.tan(abs(turn[i]) / 2)
    for i in range(n):
        need = tangent[i] + tangent[(i + 1) % n]
        if need > side_len[i] + 1e-6:
            raise ValueError(
                f"fillets of {_corner_name(spec, i)} and {_corner_name(spec, i + 1)} do not fit: "
                f"they need {need:.1f} m of the {side_len[i]:.1f} m side between them "
                "(reduce a radius or lengthen the side)")
    total = float(turn.sum())
    if abs(total + 2 * math.pi) < 1e-6:
        raise ValueError("corners run clockwise; list them counter-clockwise")
    if abs(total - 2 * math.pi) > 1e-6:
        raise ValueError(f"corners turn {math.degrees(total):.0f} deg in all, not 360: "
                         "the polygon crosses itself")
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
            segs.append(Segment(float(b[0]), float(b[1]), h, r * abs(turn[k]),
                                math.copysign(1.0 / r, turn[k])))
    return tuple(segs)


def _check_clearance(spec: TrackSpec) -> None:
    s, pts = _samples(spec, 4.0)
    total = length_m(spec)
    ds = np.abs(s[:, None] - s[None, :])
    ds = np.minimum(ds, total - ds)
    dist = np.hypot(pts[:, None, 0] - pts[None, :, 0], pts[:, None, 1] - pts[None, :, 1])
    need = spec.road_width_m + _GRASS_M
    bad = np.argwhere((ds > _CLEARANCE_WINDOW_M) & (dist < need))
    if len(bad):
        i, j = bad[0]
        raise ValueError(f"the track passes within {dist[i, j]:.1f} m of itself (need {need:g} m) "
                         f"near ({pts[i][0]:.0f}, {pts[i][1]:.0f}) and "
                         f"({pts[j][0]:.0f}, {pts[j][1]:.0f})")


# ---------------------------------------------------------------- derived geometry


@lru_cache(maxsize=64)
def length_m(spec: TrackSpec) -> float:
    return float(sum(g.length_m for g in geometry(spec)))


def min_radius_m(spec: TrackSpec) -> float:
    return min(c.radius_m for c in spec.corners)


def _samples(spec: TrackSpec, spacing_m: float) -> tuple[np.ndarray, np.ndarray]:
    """(s_m, points) from s = 0, at most spacing_m apart, segment starts included, no end."""
    s_all, p_all, s0 = [], [], 0.0
    for g in geometry(spec):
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
    s = s_m % length_m(spec)
    for g in geometry(spec):
        if s <= g.length_m:
            return g.point(s)
        s -= g.length_m
    return geometry(spec)[-1].point(geometry(spec)[-1].length_m)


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
            phi = np.arctan2(p[:, 1] - c[1], p[:, 0] - c[0]) - math.atan2(p0[1] - c[1],
                                                                          p0[0] - c[0])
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


# ---------------------------------------------------------------- SUMO network


def spec_hash(spec: TrackSpec) -> str:
    """Hash of everything that shapes the net (not the description), builder included."""
    d = asdict(spec)
    del d["description"], d["variants"]
    d |= {"builder": BUILDER_VERSION, "netconvert": NETCONVERT_OPTIONS}
    return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()[:16]


def _edge_splits(spec: TrackSpec) -> np.ndarray:
    """Node positions s_m (n0 at s = 0), all on straights (see _NODE_MARGIN_M): lanes meeting at
    a node on or near a curve are left ~0.3 m apart by netconvert."""
    segs = geometry(spec)
    total = length_m(spec)
    if segs[0].curvature_1pm != 0.0 or segs[0].length_m < _NODE_MARGIN_M:
        raise ValueError(f"side 0 ({_corner_name(spec, 0)} -> {_corner_name(spec, 1)}) needs a "
                         f"straight part of {2 * _NODE_MARGIN_M:g} m at least for the start")
    starts = np.cumsum([0.0] + [g.length_m for g in segs])
    room = [(a + _NODE_MARGIN_M, a + g.length_m - _NODE_MARGIN_M)
            for g, a in zip(segs, starts[:-1], strict=True)
            if g.curvature_1pm == 0.0 and g.length_m > 2 * _NODE_MARGIN_M]
    k = int(np.clip(round(total / 600.0), 4, 8))
    splits = [0.0]
    for t in np.arange(1, k) * (total / k):
        s = min((float(np.clip(t, a, b)) for a, b in room), key=lambda c: abs(c - t))
        if s - splits[-1] >= _MIN_EDGE_M and total - s >= _MIN_EDGE_M:
            splits.append(s)
    if len(splits) < 2:
        raise ValueError("the loop needs straights in two places at least to split it into edges")
    return np.array(splits)


def _edge_shapes(spec: TrackSpec) -> list[np.ndarray]:
    """Centreline polyline of each edge: straights by their end points, arcs every ARC_SPACING_M."""
    knots: list[np.ndarray] = []
    s0 = 0.0
    for g in geometry(spec):
        n = 1 if g.curvature_1pm == 0.0 else math.ceil(g.length_m / ARC_SPACING_M)
        knots.append(s0 + np.arange(n) * (g.length_m / n))
        s0 += g.length_m
    knot_s = np.concatenate(knots)
    splits = np.append(_edge_splits(spec), s0)
    shapes = []
    for a, b in zip(splits[:-1], splits[1:], strict=True):
        ss = np.concatenate([[a], knot_s[(knot_s > a + 0.05) & (knot_s < b - 0.05)], [b]])
        shapes.append(np.array([point_at(spec, float(s)) for s in ss]))
    return shapes


def write_plain_xml(spec: TrackSpec, prefix: Path) -> tuple[Path, Path, Path]:
    """SUMO plain XML (PREFIX.nod.xml, .edg.xml, .con.xml) for the loop."""
    shapes, starts = _edge_shapes(spec), _edge_splits(spec)
    k = len(shapes)
    nodes, edges, cons = ET.Element("nodes"), ET.Element("edges"), ET.Element("connections")
    for i, sh in enumerate(shapes):
        ET.SubElement(nodes, "node", id=f"n{i}", x=f"{sh[0][0]:.3f}", y=f"{sh[0][1]:.3f}",
                      type="priority")
        e = ET.SubElement(edges, "edge", {"id": f"e{i}", "from": f"n{i}", "to": f"n{(i + 1) % k}",
                                          "numLanes": str(spec.lanes), "priority": "1",
                                          "speed": f"{spec.speed_limit_kmh / 3.6:.4f}",
                                          "width": f"{spec.lane_width_m:g}",
                                          "spreadType": "center",  # shape = carriageway middle
                                          "shape": " ".join(f"{x:.3f},{y:.3f}" for x, y in sh)})
        params = {"cosim.s0_m": f"{starts[i]:.3f}"}
        if i == 0:
            params |= {"cosim.track": spec.name, "cosim.role": spec.role,
                       "cosim.spec_hash": spec_hash(spec),
                       "cosim.edges": " ".join(f"e{j}" for j in range(k)),
                       "cosim.direction": "counter-clockwise",
                       "cosim.length_m": f"{length_m(spec):.3f}",
                       "cosim.min_radius_m": f"{min_radius_m(spec):g}"}
        for key, val in params.items():
            ET.SubElement(e, "param", key=key, value=val)
        for lane in range(spec.lanes):
            ET.SubElement(cons, "connection", {"from": f"e{i}", "to": f"e{(i + 1) % k}",
                                               "fromLane": str(lane), "toLane": str(lane)})
    paths = []
    for tree, suffix in ((nodes, "nod"), (edges, "edg"), (cons, "con")):
        p = prefix.with_name(f"{prefix.name}.{suffix}.xml")
        ET.indent(tree)
        ET.ElementTree(tree).write(p, encoding="unicode")
        paths.append(p)
    return paths[0], paths[1], paths[2]


def build_net(spec: TrackSpec, out_dir: str | Path = NETS_DIR) -> Path:
    """Write OUT_DIR/NAME.net.xml for this spec (not its variants) with netconvert."""
    import sumolib

    out = Path(out_dir) / f"{spec.name}.net.xml"
    out.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        nod, edg, con = write_plain_xml(spec, Path(tmp) / spec.name)
        res = subprocess.run([sumolib.checkBinary("netconvert"), "--node-files", str(nod),
                              "--edge-files", str(edg), "--connection-files", str(con),
                              *NETCONVERT_OPTIONS, "--output-file", str(out)],
                             capture_output=True, text=True)
    if res.returncode != 0 or res.stderr.strip():
        raise RuntimeError(f"netconvert failed or warned for {spec.name}:\n{res.stderr}")
    # netconvert's header holds a timestamp and temp paths: replace it so rebuilds are identical
    options = " ".join(NETCONVERT_OPTIONS).replace("--", "")  # "--" is illegal in a comment
    header = (f"<!-- cosim track {spec.name!r}: generated by `python -m cosim.tracks` from "
              f"sumo_nets/specs; do not edit. spec_hash={spec_hash(spec)}; netconvert options "
              f"{options}. Driven counter-clockwise, edges e0..e{len(_edge_splits(spec)) - 1} "
              "in driving order from the start. -->")
    text = re.sub(r"<!-- generated on .*?-->", header, out.read_text(), count=1, flags=re.DOTALL)
    out.write_text(text)
    _check_joins(out, len(_edge_splits(spec)), spec.lanes)
    return out


def _check_joins(net: Path, n_edges: int, lanes: int) -> None:
    """Each lane must end exactly where the same lane of the next edge starts."""
    shape = {ln.get("id"): ln.get("shape").split() for ln in ET.parse(net).iter("lane")}
    for i in range(n_edges):
        for j in range(lanes):
            a = np.array(shape[f"e{i}_{j}"][-1].split(","), dtype=float)
            b = np.array(shape[f"e{(i + 1) % n_edges}_{j}"][0].split(","), dtype=float)
            if np.hypot(*(a - b)) > _JOIN_TOL_M:
                raise RuntimeError(f"{net.name}: lane e{i}_{j} ends {np.hypot(*(a - b)):.3f} m "
                                   f"from the start of the next edge's lane {j}")


def build_all(specs_dir: str | Path = SPECS_DIR, out_dir: str | Path = NETS_DIR) -> list[Path]:
    """Build every spec in specs_dir and its variants; returns the written net paths."""
    return [build_net(s, out_dir) for p in sorted(Path(specs_dir).glob("*.yaml"))
            for s in load_spec(p).expanded()]


def shipped_specs(include_variants: bool = True) -> list[TrackSpec]:
    return list(_shipped(include_variants, _specs_stamp()))


def _specs_stamp() -> tuple:
    """Changes whenever a spec file does: the cache key of the validated specs."""
    return tuple((p.name, p.stat().st_mtime_ns) for p in sorted(SPECS_DIR.glob("*.yaml")))


@lru_cache(maxsize=4)
def _shipped(include_variants: bool, stamp: tuple) -> tuple[TrackSpec, ...]:
    # Loading validates every spec (a geometric check of ~0.04 s each): once per process.
    specs = [load_spec(SPECS_DIR / name) for name, _ in stamp]
    return tuple(v for s in specs for v in s.expanded()) if include_variants else tuple(specs)


def track_names(include_variants: bool = True) -> list[str]:
    """Names of the shipped tracks, variants such as oval_2lane included unless asked not to."""
    return [s.name for s in shipped_specs(include_variants)]


def resolve_network(name_or_path: str | Path) -> Path:
    """A track name -> its shipped .net.xml; an existing file -> itself; else ValueError."""
    if Path(name_or_path).is_file():
        return Path(name_or_path)
    names = track_names()
    if str(name_or_path) not in names:
        raise ValueError(f"{str(name_or_path)!r} is neither a file nor a track; known tracks: "
                         + ", ".join(names))
    net = NETS_DIR / f"{name_or_path}.net.xml"
    if not net.is_file():
        raise ValueError(f"track {name_or_path!r} is not built; run python -m cosim.tracks")
    return net


# ---------------------------------------------------------------- CLI


def main() -> None:
    from cosim.trackplot import plot_tracks

    for p in build_all():
        print(f"wrote {p}")
    print(f"wrote {plot_tracks()}")


if __name__ == "__main__":
    main()
