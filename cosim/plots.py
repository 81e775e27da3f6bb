"""Figures for `cosim plot`: a sweep's results.csv, a training loss.csv, an evaluation smae.json.

results.csv: each metric against one grid column (default agents.count, the traffic density), one
line per combination of the group columns (default network and controller.kind, those present),
the line the mean over every other grid column (the seeds), the band its min–max (or ±1 sd).
Only points with status ok are drawn; the figure says how many were left out.
"""

from __future__ import annotations

import csv
import json
import math
import statistics
import textwrap
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from cosim.config.io import ConfigError  # noqa: E402

DEFAULT_X = "agents.count"
DEFAULT_GROUPS = ("network", "controller.kind")
DEFAULT_FIGURES = {
    # laps beside damage: a run that ended early (the Host left the road) had less time to collide
    "damage": ("Damage against traffic density", ("damage_host", "damage_agents", "laps")),
    "contacts": ("Contacts against traffic density", ("collisions_total", "collisions_host")),
}
LABELS = {
    "agents.count": "Agents on the track (traffic density)",
    "damage_host": "Host damage (points)",
    "damage_agents": "Agents' damage (points, all Agents)",
    "collisions_total": "contacts, all cars (count)",
    "collisions_host": "contacts involving the Host (count)",
    "laps": "laps driven (1 = the run finished)",
    "mean_speed_kmh": "Host mean speed (km/h)",
    "wall_time_s": "wall time of a run (s)",
    "dmae_angle": "dMAE Angle (rad)",
    "dmae_to_middle": "dMAE toMiddle (m)",
    "dmae_d1": "dMAE D1 (m)",
    "dmae_d2": "dMAE D2 (m)",
    "dmae_d3": "dMAE D3 (m)",
}
UNITS = {"_kmh": "km/h", "_mps": "m/s", "_m": "m", "_s": "s", "_rad": "rad"}
INDICATORS = (("angle", "Angle (rad)"), ("to_middle", "toMiddle (m)"), ("d1", "D1 (m)"),
              ("d2", "D2 (m)"), ("d3", "D3 (m)"))  # fmt: skip
STYLES = (("-", "o"), ("--", "s"), (":", "^"), ("-.", "D"))  # line style, marker
ZERO_BASED = ("damage_", "collisions_")  # counts: their axis starts at zero
DPI = 120


def label(column: str) -> str:
    if column in LABELS:
        return LABELS[column]
    for suffix, unit in UNITS.items():
        if column.endswith(suffix):
            return f"{column} ({unit})"
    return column


def plot_path(
    path: str | Path,
    *,
    x: str | None = None,
    y: Sequence[str] | None = None,
    group: Sequence[str] | None = None,
    spread: str = "minmax",
    svg: bool = False,
) -> list[Path]:
    """Write the figures of a results.csv (or a sweep folder), loss.csv or smae.json."""
    p = Path(path)
    if p.is_dir() and (p / "results.csv").is_file():
        p = p / "results.csv"
    if not p.is_file():
        raise ConfigError(f"{p}: no such file")
    kind = "smae" if p.suffix == ".json" else _csv_kind(p)
    if kind != "results" and (x or y or group is not None):
        raise ConfigError(f"{p}: --x, --y and --group apply to a sweep's results.csv only")
    if kind == "smae":
        return plot_smae(p, svg=svg)
    if kind == "loss":
        return plot_loss(p, svg=svg)
    return plot_results(p, x=x, y=y, group=group, spread=spread, svg=svg)


def _csv_kind(p: Path) -> str:
    with open(p, newline="") as f:
        header = next(csv.reader(f), [])
    if "iteration" in header and "loss" in header:
        return "loss"
    if "status" in header:
        return "results"
    raise ConfigError(f"{p}: neither a sweep's results.csv nor a training loss.csv")


def _save(fig, png: Path, svg: bool) -> list[Path]:
    fig.savefig(png, dpi=DPI)
    out = [png]
    if svg:
        fig.savefig(png.with_suffix(".svg"))
        out.append(png.with_suffix(".svg"))
    plt.close(fig)
    return out


# ---------------------------------------------------------------- results.csv


def _number(text: str) -> float | None:
    try:
        value = float(text)
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def plot_results(
    p: Path,
    *,
    x: str | None = None,
    y: Sequence[str] | None = None,
    group: Sequence[str] | None = None,
    spread: str = "minmax",
    svg: bool = False,
) -> list[Path]:
    with open(p, newline="") as f:
        reader = csv.DictReader(f)
        header = list(reader.fieldnames or [])
        rows = list(reader)
    grid = header[: header.index("status")]
    x = x or DEFAULT_X
    groups = [g for g in DEFAULT_GROUPS if g in grid] if group is None else list(group)
    asked = [(x, "--x"), *((g, "--group") for g in groups), *((m, "--y") for m in y or ())]
    for key, what in asked:
        if key not in header:
            raise ConfigError(f"{p}: {what} {key}: no such column (columns: {', '.join(header)})")
    if spread not in ("minmax", "sd", "none"):
        raise ConfigError(f"--spread: expected minmax, sd or none, got {spread!r}")
    figures = DEFAULT_FIGURES if not y else {"_".join(y) + f"_vs_{x}": (None, tuple(y))}
    ok = [r for r in rows if r["status"] == "ok"]
    left_out = len(rows) - len(ok)
    over = [c for c in grid if c != x and c not in groups]
    out: list[Path] = []
    for stem, (title, metrics) in figures.items():
        fig = _results_figure(ok, x, metrics, groups, over, spread)
        # About 16 characters of 8-point text per inch of figure width.
        note = textwrap.fill(_note(over, spread, left_out, rows), int(fig.get_figwidth() * 16))
        fig.suptitle(f"{title or ', '.join(metrics) + ' against ' + x} — {p.parent.name}")
        fig.text(0.01, 0.01, note, fontsize=8, color="0.35", ha="left", va="bottom")
        lines = note.count("\n") + 1 if note else 0
        fig.tight_layout(rect=(0, 0.045 * lines, 1, 1))
        out += _save(fig, p.with_name(f"{stem}.png"), svg)
    return out


def _note(over: list[str], spread: str, left_out: int, rows: list[dict]) -> str:
    parts = []
    if over:
        band = {"minmax": "spread: min–max", "sd": "spread: ±1 sd", "none": "no spread"}[spread]
        parts.append(f"each point the mean over {', '.join(over)}; {band}")
    if left_out:
        counts = {s: sum(r["status"] == s for r in rows) for s in ("failed", "pending")}
        what = ", ".join(f"{n} {s}" for s, n in counts.items() if n) or f"{left_out} not ok"
        parts.append(f"not shown: {what} of {len(rows)} points")
    return " · ".join(parts)


def _results_figure(rows, x: str, metrics, groups, over, spread: str):
    xs_all = [r[x] for r in rows]
    numeric_x = all(_number(v) is not None for v in xs_all)
    categories = list(dict.fromkeys(xs_all))
    keys = list(dict.fromkeys(tuple(r[g] for g in groups) for r in rows))
    # The first group column picks the colour, the second the line style: 2 × 4 lines stay
    # readable. Each line is nudged sideways a little so equal lines (all zero) stay visible.
    firsts = list(dict.fromkeys(key[:1] + key[2:] for key in keys))
    seconds = list(dict.fromkeys(key[1:2] for key in keys))
    nums = sorted({v for v in map(_number, xs_all) if v is not None}) if numeric_x else []
    step = min((b - a for a, b in zip(nums, nums[1:])), default=1.0) if numeric_x else 1.0
    fig, axes = plt.subplots(1, len(metrics), figsize=(5.6 * len(metrics), 4.4), squeeze=False)
    colours = plt.get_cmap("tab10")
    for ax, metric in zip(axes[0], metrics):
        for k, key in enumerate(keys):
            nudge = (k - (len(keys) - 1) / 2) * 0.03 * step
            colour = colours(firsts.index(key[:1] + key[2:]) % 10)
            style = STYLES[seconds.index(key[1:2]) % len(STYLES)]
            sel = [r for r in rows if tuple(r[g] for g in groups) == key]
            by_x: dict[str, list[float]] = {}
            for r in sel:
                value = _number(r[metric])
                if value is not None:
                    by_x.setdefault(r[x], []).append(value)
            order = sorted(by_x, key=lambda v: _number(v) if numeric_x else categories.index(v))
            if not order:
                continue
            pos = [(_number(v) if numeric_x else categories.index(v)) + nudge for v in order]
            means = [statistics.fmean(by_x[v]) for v in order]
            if spread == "minmax":
                lo, hi = [min(by_x[v]) for v in order], [max(by_x[v]) for v in order]
            elif spread == "sd":
                sds = [statistics.pstdev(by_x[v]) for v in order]
                lo = [m - s for m, s in zip(means, sds)]
                hi = [m + s for m, s in zip(means, sds)]
            name = " · ".join(key) if key else "all points"
            n = max(len(by_x[v]) for v in order)
            text = f"{name} (n={n})" if over else name
            if not numeric_x:  # categories: no line between them, the spread as error bars
                err = None
                if spread != "none" and over:
                    err = [[m - a for m, a in zip(means, lo)], [b - m for m, b in zip(means, hi)]]
                ax.errorbar(pos, means, yerr=err, color=colour, ls="none", marker=style[1],
                            ms=6, capsize=4, label=text)  # fmt: skip
                continue
            ax.plot(pos, means, color=colour, lw=1.6, ms=5, ls=style[0], marker=style[1],
                    label=text)  # fmt: skip
            if spread != "none" and over:
                ax.fill_between(pos, lo, hi, color=colour, alpha=0.15, lw=0)
        ax.set_xlabel(label(x))
        ax.set_ylabel(label(metric))
        ax.set_title(label(metric), fontsize=10)
        ax.grid(alpha=0.3)
        if not numeric_x:
            ax.set_xticks(range(len(categories)), categories, rotation=20)
            ax.set_xlim(-0.5, len(categories) - 0.5)
        elif len(set(xs_all)) <= 12:
            ax.set_xticks(sorted({_number(v) for v in xs_all}))
        values = [v for r in rows if (v := _number(r[metric])) is not None]
        if metric.startswith(ZERO_BASED) and values and min(values) >= 0:
            top = ax.get_ylim()[1] if max(values) > 0 else 1.0
            ax.set_ylim(-0.03 * top, top)  # a line at zero stays visible above the frame
    if keys and any(ax.get_legend_handles_labels()[0] for ax in axes[0]):
        title = " · ".join(groups) if groups else None
        axes[0][0].legend(fontsize=8, title=title, title_fontsize=8)
    return fig


# ---------------------------------------------------------------- loss.csv, smae.json


def plot_loss(p: Path, *, svg: bool = False) -> list[Path]:
    """The training curves (the paper's Figs. 2–4), drawn as training draws them."""
    from cosim.perception.training.log import plot_losses

    png = p.with_suffix(".png")
    plot_losses(p, png)
    out = [png]
    if svg:
        plot_losses(p, png.with_suffix(".svg"))
        out.append(png.with_suffix(".svg"))
    return out


def plot_smae(p: Path, *, svg: bool = False) -> list[Path]:
    """An evaluation's sMAE per indicator beside the paper's Table 1 (one panel per unit)."""
    from cosim.perception.training.evaluate import PAPER_TABLE1

    try:
        result = json.loads(p.read_text())
    except ValueError:
        raise ConfigError(f"{p}: not valid JSON") from None
    if not isinstance(result, dict) or not any(k in result for k, _ in INDICATORS):
        raise ConfigError(f"{p}: no sMAE values (angle, to_middle, d1, d2, d3)")
    ours = f"{result.get('model', 'this model')} (ours)"
    columns = {ours: result, **PAPER_TABLE1}
    colours = ["tab:blue", "0.55", "0.7", "0.82"]
    fig, axes = plt.subplots(1, len(INDICATORS), figsize=(15, 3.9))
    for ax, (key, title) in zip(axes, INDICATORS):
        values = [columns[c].get(key) for c in columns]
        top = max((v for v in values if isinstance(v, (int, float))), default=1.0) or 1.0
        for i, v in enumerate(values):
            if isinstance(v, (int, float)):
                ax.bar(i, v, color=colours[i % len(colours)], width=0.7)
                ax.text(i, v + 0.02 * top, f"{v:.3f}", ha="center", va="bottom", fontsize=7)
            else:
                ax.text(i, 0.03 * top, "n/a", ha="center", va="bottom", fontsize=7, color="0.4")
        ax.set_xticks(range(len(columns)), list(columns), rotation=35, ha="right", fontsize=8)
        ax.set_ylim(0, top * 1.18)
        ax.set_xlim(-0.6, len(columns) - 0.4)  # keeps an "n/a" first column inside the frame
        ax.set_title(title, fontsize=10)
        ax.grid(axis="y", alpha=0.3)
    axes[0].set_ylabel("mean absolute error")
    frames = result.get("frames")
    where = Path(str(result.get("dataset", ""))).name or p.parent.name
    fig.suptitle(
        f"Static MAE on {where}" + (f" ({frames} frames)" if frames else "")
        + " beside the paper's Table 1 (grey)"
    )  # fmt: skip
    fig.tight_layout()
    return _save(fig, p.with_suffix(".png"), svg)
