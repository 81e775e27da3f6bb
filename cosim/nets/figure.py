"""The figure of every shipped track, all at one scale: sumo_nets/tracks.png."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from cosim.nets.geometry import TrackSpec, centreline, geometry, length_m, min_radius_m, point_at
from cosim.nets.specs import ROLES, shipped_specs
from cosim.paths import NETS_DIR

_COLOUR = {"train": "#4a4a4a", "test": "#b03030", "external-test": "#2060a0"}
_ACCENT = "#e07000"


def _offset(pts: np.ndarray, d_m: float) -> np.ndarray:
    """The closed polyline shifted d_m to the left of the driving direction, end repeated."""
    t = np.roll(pts, -1, axis=0) - np.roll(pts, 1, axis=0)
    t /= np.hypot(t[:, 0], t[:, 1])[:, None]
    out = pts + d_m * np.stack([-t[:, 1], t[:, 0]], axis=1)
    return np.vstack([out, out[:1]])


def _draw_road(ax, spec: TrackSpec, pts: np.ndarray, lw: float) -> None:
    half = spec.road_width_m / 2
    right, left = _offset(pts, -half), _offset(pts, half)
    ax.fill(
        np.r_[right[:, 0], left[::-1, 0]], np.r_[right[:, 1], left[::-1, 1]], color="#c8c8c8", lw=0
    )
    for j in range(1, spec.lanes):
        lane = _offset(pts, -half + j * spec.lane_width_m)
        ax.plot(lane[:, 0], lane[:, 1], color="white", lw=lw / 2, ls=(0, (4, 4)))
    for side in (right, left):
        ax.plot(side[:, 0], side[:, 1], color=_COLOUR[spec.role], lw=lw)


def _arrow(ax, pts: np.ndarray, i: int, step: int, **kw) -> None:
    ax.annotate(
        "",
        xy=pts[(i + step) % len(pts)],
        xytext=pts[i],
        arrowprops=dict(arrowstyle="-|>", color=_ACCENT, **kw),
    )


def _inset(ax, spec: TrackSpec, pts: np.ndarray, lo: np.ndarray, span: np.ndarray) -> None:
    """Zoom (160 m wide) on the tightest bend, in the panel corner the track leaves emptiest."""
    from matplotlib.patches import Rectangle

    s, radius, focus_s = 0.0, math.inf, 0.0
    for g in geometry(spec):
        if g.curvature_1pm and 1 / abs(g.curvature_1pm) < radius - 1e-9:
            radius, focus_s = 1 / abs(g.curvature_1pm), s + g.length_m / 2
        s += g.length_m
    focus = point_at(spec, focus_s)
    frac, w = 0.27, 160.0
    h = w * span[1] / span[0]

    def crowd(xy: tuple[float, float]) -> int:
        a, b = lo + np.array(xy) * span, lo + (np.array(xy) + frac) * span
        return int(np.all((pts >= a) & (pts <= b), axis=1).sum())

    where = min([(0.72, 0.01), (0.01, 0.72), (0.72, 0.72), (0.01, 0.01)], key=crowd)
    ins = ax.inset_axes([where[0], where[1], frac, frac])
    _draw_road(ins, spec, pts, lw=1.0)
    near = np.flatnonzero(np.hypot(*(pts - focus).T) < w / 2)
    _arrow(ins, pts, int(near[len(near) // 2]), 20, lw=1.2, mutation_scale=12)
    ins.set_xlim(focus[0] - w / 2, focus[0] + w / 2)
    ins.set_ylim(focus[1] - h / 2, focus[1] + h / 2)
    ins.text(0.03, 0.04, f"R {radius:g} m", transform=ins.transAxes, fontsize=7)
    ins.set_xticks([])
    ins.set_yticks([])
    for side in ins.spines.values():
        side.set_edgecolor(_ACCENT)
    # a box, not indicate_inset_zoom: its connector lines would cross the track
    ax.add_patch(Rectangle(tuple(focus - [w / 2, h / 2]), w, h, fill=False, ec=_ACCENT, lw=1.0))


def plot_tracks(out_png: str | Path = NETS_DIR / "tracks.png", bar_m: float = 500.0) -> Path:
    """One panel per shipped track (no variants), all at one metres scale."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    specs = sorted(shipped_specs(False), key=lambda s: (ROLES.index(s.role), s.name))
    lines = {s.name: centreline(s, 1.0) for s in specs}
    span = np.max([np.ptp(p, axis=0) for p in lines.values()], axis=0) * 1.1 + 300.0  # x, y
    cols, rows = 3, math.ceil(len(specs) / 3)
    fig, axes = plt.subplots(
        rows, cols, squeeze=False, figsize=(5.4 * cols, (5.4 * span[1] / span[0] + 0.6) * rows)
    )
    for ax in axes.flat:
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_visible(False)
    for ax, spec in zip(axes.flat, specs, strict=False):
        ax.set_visible(True)
        pts = lines[spec.name]
        _draw_road(ax, spec, pts, lw=0.8)
        for frac in (0.25, 0.5, 0.75):
            _arrow(ax, pts, int(frac * len(pts)), 8, lw=1.2, mutation_scale=14)
        ax.annotate(
            "start",
            xy=pts[0],
            xytext=pts[0] + [0.0, 0.1 * span[1]],
            ha="center",
            fontsize=8,
            color=_ACCENT,
            arrowprops=dict(arrowstyle="-|>", color=_ACCENT),
        )
        ax.plot(*pts[0], marker="o", ms=5, color=_ACCENT)
        lo = (pts.min(axis=0) + pts.max(axis=0) - span) / 2
        ax.set_xlim(lo[0], lo[0] + span[0])
        ax.set_ylim(lo[1], lo[1] + span[1])
        x0, y0 = lo + span * 0.04
        ax.plot([x0, x0 + bar_m], [y0, y0], color="black", lw=2.5)
        ax.text(x0 + bar_m / 2, y0 + span[1] * 0.02, f"{bar_m:g} m", ha="center", fontsize=8)
        _inset(ax, spec, pts, lo, span)
        lanes = f"{spec.lanes} x {spec.lane_width_m:g} m lanes"
        if spec.variants:
            lanes += " (+ " + ", ".join(map(str, spec.variants)) + "-lane variants)"
        ax.set_title(
            f"{spec.name}  [{spec.role}]\n{length_m(spec) / 1000:.2f} km, min radius "
            f"{min_radius_m(spec):g} m, {lanes}",
            fontsize=10,
            color=_COLOUR[spec.role],
        )
    fig.suptitle(
        f"cosim tracks: SUMO frame (x east, y north), all panels at one scale (bar "
        f"{bar_m:g} m), driven counter-clockwise (orange arrows); insets: the tightest "
        "bend, 160 m wide",
        fontsize=11,
    )
    fig.tight_layout(h_pad=1.5)
    fig.savefig(out_png, dpi=130)
    plt.close(fig)
    return Path(out_png)


# ---------------------------------------------------------------- procedural networks
_LANE_COLOUR = {2: "#3b7dd8", 3: "#6a6a6a", 4: "#9b59b6"}
_WIDTH_COLOUR = "#1a9850"


def _runs(values: np.ndarray) -> list[tuple[int, int]]:
    """(first, last + 1) sample of each run of equal values."""
    cuts = np.flatnonzero(np.diff(values)) + 1
    return list(zip(np.r_[0, cuts].tolist(), np.r_[cuts, len(values)].tolist(), strict=True))


def _network_map(ax, road, entry: dict) -> None:
    """The carriageway in the network frame, coloured by lane count; changes marked."""
    n = len(road.xy)
    for lo, hi in _runs(road.lane_count):
        i = np.unique(np.r_[lo : min(hi + 1, n) : 5, min(hi, n - 1)])  # 5 m: finer is invisible
        left = road.point(i * road.ds_m, road.left_border_m[i])
        right = road.point(i * road.ds_m, road.right_border_m[i])
        ring = np.vstack([left, right[::-1]])
        ax.fill(*ring.T, color=_LANE_COLOUR.get(int(road.lane_count[lo]), "k"), lw=0.6,
                ec=_LANE_COLOUR.get(int(road.lane_count[lo]), "k"))  # fmt: skip
    lo, hi = road.xy.min(axis=0), road.xy.max(axis=0)
    span, mid = float(max(hi - lo)) * 1.1 + 150.0, (lo + hi) / 2
    ax.set_xlim(mid[0] - span / 2, mid[0] + span / 2)
    ax.set_ylim(mid[1] - span / 2, mid[1] + span / 2)
    for frac in (0.2, 0.45, 0.7):
        i = int(frac * n)
        style = dict(arrowstyle="-|>", color="black", lw=1.2, mutation_scale=12)
        ax.annotate("", xy=road.xy[(i + 30) % n], xytext=road.xy[i], arrowprops=style)
    ax.plot(*road.xy[0], marker="o", ms=5, color=_ACCENT)
    for c in entry["changes"]:
        p = road.point(c["s_m"])
        if c["kind"] == "width":
            ax.plot(*p, marker="o", ms=4, mfc="none", mew=1.2, color=_WIDTH_COLOUR)
        else:
            ax.plot(*p, marker="^" if c["to"] > c["from"] else "v", ms=6, color=_ACCENT)
    bar = 500.0 if span > 1600 else 200.0
    x0, y0 = mid - span * 0.45
    ax.plot([x0, x0 + bar], [y0, y0], color="black", lw=2.5)
    ax.text(x0 + bar / 2, y0 + span * 0.015, f"{bar:g} m", ha="center", fontsize=7)


def _lane_strip(ax, road, entry: dict) -> None:
    """Lanes along the route, straightened: s (km) against d (m, + left of the Road's
    centreline), the pavement coloured by lane count, lane lines white."""
    s = np.arange(len(road.xy)) * road.ds_m / 1000.0
    for lo, hi in _runs(road.lane_count):
        sl = slice(lo, min(hi + 1, len(s)))
        colour = _LANE_COLOUR.get(int(road.lane_count[lo]), "k")
        ax.fill_between(s[sl], road.right_border_m[sl], road.left_border_m[sl], color=colour,
                        lw=0, step="post")  # fmt: skip
    for j in range(road.lane_offsets_m.shape[1] - 1):
        ax.plot(s, road.lane_offsets_m[:, j] + road.lane_widths_m[:, j] / 2, color="white",
                lw=0.5, drawstyle="steps-post")  # fmt: skip
    for c in entry["changes"]:
        colour = _WIDTH_COLOUR if c["kind"] == "width" else _ACCENT
        ax.axvline(c["s_m"] / 1000.0, color=colour, lw=0.7, ls=":", zorder=0)
    ax.set_xlim(0.0, s[-1])
    ax.set_ylim(-10.5, 10.5)
    ax.tick_params(labelsize=7, length=2)
    ax.set_xlabel("s along the route, km", fontsize=7, labelpad=1)
    ax.set_ylabel("d, m", fontsize=7, labelpad=1)


def plot_networks(
    net_dir: Path, entries: list[dict], out_png: Path, roads: dict | None = None
) -> Path:
    """One panel per network of a networks.json: a map (own scale) of the carriageway
    coloured by lane count, and below it the lanes along the route, straightened. `roads`:
    the networks' Roads by name where already built."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    from cosim.road.build import road_from_net

    cols = min(4, len(entries))
    rows = math.ceil(len(entries) / cols)
    height = 5.6 * rows + 1.0  # inches: per row a title, a square map, a strip
    fig = plt.figure(figsize=(4.2 * cols, height))
    grid = fig.add_gridspec(rows, cols, hspace=0.28, wspace=0.15, left=0.035, right=0.99,
                            top=1 - 0.95 / height, bottom=0.55 / height)  # fmt: skip
    for k, entry in enumerate(entries):
        row, col = divmod(k, cols)
        route = () if entry["closed"] else tuple(entry["route"])
        road = (roads or {}).get(entry["name"]) or road_from_net(net_dir / entry["file"], route)
        cell = grid[row, col].subgridspec(2, 1, height_ratios=[4.0, 0.75], hspace=0.04)
        ax = fig.add_subplot(cell[0])
        _network_map(ax, road, entry)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        widths = "/".join(f"{w:.2f}" for w in entry["lane_widths_m"])
        lanes = "/".join(map(str, entry["lane_counts"]))
        shown = ("merge_lane", "lane_drop", "added_lane", "width_change", "s_bend")
        kinds = [f.replace("_", " ") for f in entry["features"] if f in shown]
        ax.set_title(
            f"{entry['name']}  [{entry['role']}, seed {entry['seed']}]\n"
            f"{'loop' if entry['closed'] else 'open'} {entry['length_m'] / 1000:.2f} km, "
            f"R >= {entry['min_radius_m']:.0f} m, {lanes} lanes x {widths} m\n"
            + (", ".join(kinds) or "no lane or width change"),
            fontsize=8,
        )
        _lane_strip(fig.add_subplot(cell[1]), road, entry)
    handles = [Line2D([], [], color=c, lw=6, label=f"{n} lanes") for n, c in _LANE_COLOUR.items()]
    handles += [
        Line2D([], [], color=_ACCENT, marker="^", ls="", label="lane added (right, tapered)"),
        Line2D([], [], color=_ACCENT, marker="v", ls="", label="lane ends (right, tapered)"),
        Line2D([], [], color=_WIDTH_COLOUR, marker="o", mfc="none", ls="", label="width change"),
    ]
    fig.legend(handles=handles, loc="lower center", ncol=6, fontsize=9, frameon=False)
    fig.suptitle(
        "cosim procedural networks (cosim.nets.random)\nMaps: each at its own scale, orange "
        "dot = the start, arrows = the driving direction. Strips: the lanes along the route "
        "as cosim's Road has them, straightened (lane lines white)",
        fontsize=10,
        y=1 - 0.12 / height,
    )
    fig.savefig(out_png, dpi=110)
    plt.close(fig)
    return Path(out_png)
