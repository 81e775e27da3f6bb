"""In-process A/B of this checkout against another one: both cosim packages are imported into
one process under other names, and their runs alternate within it.

    python -m benchmarks.ab BASE_DIR [--part loop|render|bridge] [--pairs N] [--seconds S]

BASE_DIR is a checkout of the version to compare with (`git worktree add /tmp/base main`).
On a busy machine a core's speed moves by up to 2x between processes and stays for seconds,
so processes that alternate resolve only large changes; in one process both versions see the
same core: 100 pairs of short loop runs resolve a 2-5 % change, chunks of 20 frames a 1 %
change of the render. Both copies are written to a temporary folder as packages cosim_base
and cosim_this (their imports rewritten), with the shipped files beside them. Their results
must agree bit for bit (checked: every step of a run, every frame), costs are CPU time
(time.process_time) per step or frame, the figure the median of the pairs' ratios this/base.

Parts: `loop` runs the closed loop (the shipped CNN at 15 Hz if there is one, else the
oracle; A1-A8, 20 Agents) for S seconds per run; `render` renders the Host camera's frames of
one such run (the CNN's camera); `bridge` steps the bridge 300 times per session.
"""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import importlib
import os
import re
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

from benchmarks.closed_loop_bench import SHIPPED

THIS = Path(__file__).resolve().parent.parent
SHIPPED_DIRS = ("sumo_nets", "models", "experiments", "docs")


def copy_package(checkout: Path, name: str, folder: Path) -> None:
    """checkout/cosim as folder/name, its imports of cosim rewritten to name."""
    target = folder / name
    shutil.copytree(checkout / "cosim", target, ignore=shutil.ignore_patterns("__pycache__"))
    pattern = re.compile(r"\b(from|import) cosim(?=[. \n])|(?<=\")cosim\.")
    for path in target.rglob("*.py"):
        text = path.read_text()
        text = pattern.sub(lambda m: f"{m.group(1)} {name}" if m.group(1) else f"{name}.", text)
        path.write_text(text)


def as_package(obj, which: str):
    """A (nested) dataclass of cosim_this rebuilt from the classes of cosim_`which`."""
    if not dataclasses.is_dataclass(obj):
        return obj
    module = importlib.import_module(type(obj).__module__.replace("cosim_this", f"cosim_{which}"))
    fields = {f.name: as_package(getattr(obj, f.name), which) for f in dataclasses.fields(obj)}
    return getattr(module, type(obj).__name__)(**fields)


def modules(name: str) -> dict:
    return {m: importlib.import_module(f"{name}.{m}") for m in (
        "experiment.config", "experiment.loop", "experiment.scene", "render", "bridge",
        "perception.cnn",
    )}  # fmt: skip


class Recorder:
    """The CPU clock at each step, a hash of what the step produced, the snapshots if asked."""

    def __init__(self, keep: bool = False) -> None:
        self.clock: list[float] = []
        self.hash = hashlib.sha256()
        self.snaps: list = [] if keep else None

    def path(self, name: str) -> Path:
        return Path(os.devnull)

    def record(self, snap, truth, car, command) -> None:
        self.clock.append(time.process_time())
        self.hash.update(repr((snap, car, command)).encode())
        if self.snaps is not None:
            self.snaps.append(snap)


def loop_overrides(seconds: float) -> list[str]:
    out = ["agents.count=20", "controller.kind=a1a8", f"duration_s={seconds}", "output.plot=false"]
    if SHIPPED.is_file() and SHIPPED.with_suffix(".onnx").is_file():
        return [*out, "perception.kind=cnn", f"perception.checkpoint={SHIPPED}"]
    return [*out, "perception.kind=oracle"]


def run_loop(m: dict, overrides: list[str], keep: bool = False) -> Recorder:
    config, loop, scene = m["experiment.config"], m["experiment.loop"], m["experiment.scene"]
    recorder = Recorder(keep)
    loop.simulate(scene.prepare(config.config_from_dict({}, overrides)), recorder)
    return recorder


def pairs_of(pairs: int, measure) -> list[tuple[float, float]]:
    """measure(which) -> cost, for base and this in an order that alternates; the first pair
    warms both up and is not counted."""
    out = []
    for k in range(pairs + 1):
        order = ("base", "this") if k % 2 == 0 else ("this", "base")
        cost = {which: measure(which) for which in order}
        if k:
            out.append((cost["base"], cost["this"]))
    return out


def part_loop(mods: dict, pairs: int, seconds: float) -> tuple[list, str]:
    overrides, hashes = loop_overrides(seconds), {}

    def measure(which: str) -> float:
        r = run_loop(mods[which], overrides)
        hashes.setdefault(which, set()).add(r.hash.hexdigest())
        return (r.clock[-1] - r.clock[1]) / (len(r.clock) - 2)  # the first step is set-up

    out = pairs_of(pairs, measure)
    same = hashes["base"] == hashes["this"] and len(hashes["this"]) == 1
    return out, f"loop ({overrides[-2]}), µs a step; every step identical: {same}"


def part_render(mods: dict, pairs: int, seconds: float) -> tuple[list, str]:
    this = mods["this"]
    snaps = run_loop(this, loop_overrides(seconds), keep=True).snaps[::2]
    cfg = this["experiment.config"].config_from_dict({}, loop_overrides(seconds))
    road = this["experiment.scene"].prepare(cfg).road
    if SHIPPED.is_file():
        cnn = this["perception.cnn"]
        camera = cnn.checkpoint_camera(cnn.model_meta(SHIPPED), SHIPPED)
    else:
        camera = importlib.import_module("cosim_this.camera.model").CameraConfig(140, 105)
    cameras = {which: as_package(camera, which) for which in mods}
    render = {which: m["render"].render for which, m in mods.items()}
    frames = {w: hashlib.sha256() for w in mods}
    for snap in snaps:
        for which in mods:
            frames[which].update(render[which](snap, road, cameras[which]).tobytes())
    chunks = [snaps[k : k + 20] for k in range(0, len(snaps), 20)]
    state = {"chunk": 0}

    def measure(which: str) -> float:
        chunk = chunks[state["chunk"] % len(chunks)]
        t = time.process_time()
        for snap in chunk:
            render[which](snap, road, cameras[which])
        if which == "this":
            state["chunk"] += 1
        return (time.process_time() - t) / len(chunk)

    same = frames["base"].digest() == frames["this"].digest()
    return pairs_of(pairs, measure), f"render, µs a frame; every frame identical: {same}"


def part_bridge(mods: dict, pairs: int, seconds: float, steps: int = 300) -> tuple[list, str]:
    hashes = {}

    def measure(which: str) -> float:
        m = mods[which]
        cfg = m["experiment.config"].config_from_dict({}, ["agents.count=20"])
        scene = m["experiment.scene"].prepare(cfg)
        road, speed, s0 = scene.road, 18.0, scene.host.s_m
        d = float(road.lanes_at(s0)[0][scene.host.lane_index])
        poses = []
        for k in range(steps + 31):
            s = s0 + speed * cfg.step_s * k
            x, y = road.point(s, d)
            yaw = float(road.tangent_yaw(s))
            poses.append(m["bridge"].HostPose(float(x), float(y), yaw, speed))
        with m["experiment.scene"].open_bridge(scene, horizon_s=3600) as bridge:
            bridge.start(poses[0])
            for pose in poses[1:31]:  # the traffic settles
                bridge.step(pose)
            t = time.process_time()
            for pose in poses[31:]:
                snap = bridge.step(pose)
            cost = (time.process_time() - t) / steps
        hashes.setdefault(which, set()).add(repr(snap))
        return cost

    out = pairs_of(pairs, measure)
    return out, f"bridge step, µs; last snapshots identical: {hashes['base'] == hashes['this']}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("base", type=Path, help="the checkout to compare with")
    parser.add_argument("--part", choices=("loop", "render", "bridge"), default="loop")
    parser.add_argument("--pairs", type=int, default=60)
    parser.add_argument("--seconds", type=float, default=6.0, help="simulated s per loop run")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        copy_package(args.base.resolve(), "cosim_base", folder)
        copy_package(THIS, "cosim_this", folder)
        for name in SHIPPED_DIRS:  # cosim.paths finds them beside the package
            if (THIS / name).exists():
                (folder / name).symlink_to(THIS / name)
        sys.path.insert(0, tmp)
        mods = {which: modules(f"cosim_{which}") for which in ("base", "this")}
        part = {"loop": part_loop, "render": part_render, "bridge": part_bridge}[args.part]
        out, what = part(mods, args.pairs, args.seconds)
    base, this = [b for b, _ in out], [t for _, t in out]
    ratios = [t / b for b, t in out]
    print(what)
    print(f"base {statistics.median(base) * 1e6:.1f}, this {statistics.median(this) * 1e6:.1f}; "
          f"this/base {statistics.median(ratios):.4f} (median of {len(ratios)} pairs), "
          f"lower in {sum(r < 1 for r in ratios)}")  # fmt: skip


if __name__ == "__main__":
    main()
