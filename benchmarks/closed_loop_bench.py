"""The closed loop's speed: bare SUMO stepping of the scene vs the bridge step vs the whole loop
with oracle perception vs the whole loop with the shipped CNN (perception at 15 Hz, SUMO at
30 Hz), as per-step cost and as real-time factor, all measured in one run on one core.

    python -m benchmarks.closed_loop_bench [--seconds 60] [--repeats 3] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from pathlib import Path

from cosim.bridge import HostPose
from cosim.experiment.config import config_from_dict
from cosim.experiment.loop import simulate
from cosim.experiment.scene import initial_car, open_bridge, prepare
from cosim.paths import REPO_ROOT

SHIPPED = REPO_ROOT / "models" / "compact.pt"


class NullRecorder:
    """Records nothing but the time of each step: the loop's own cost, without output."""

    def __init__(self) -> None:
        self.steps = 0
        self.first_s = self.last_s = 0.0

    def path(self, name: str) -> Path:
        return Path(os.devnull)

    def record(self, snap, truth, car, command) -> None:
        # The first record comes after SUMO has started and the perception is set up.
        self.last_s = time.perf_counter()
        if not self.steps:
            self.first_s = self.last_s
        self.steps += 1


def loop_cost(overrides: list[str], seconds: float) -> dict:
    """`simulate` for `seconds` of simulated driving: the steady per-step cost (first to last
    step) and the start-up before the first step (SUMO, the perception's set-up: for the CNN,
    importing torch, loading and tracing the model)."""
    cfg = config_from_dict({}, [*overrides, f"duration_s={seconds}", "output.plot=false"])
    scene = prepare(cfg)
    recorder = NullRecorder()
    t0 = time.perf_counter()
    simulate(scene, recorder)
    wall = time.perf_counter() - t0
    steady = (recorder.last_s - recorder.first_s) / max(recorder.steps - 1, 1)
    return {
        "step_us": steady * 1e6,
        "startup_s": recorder.first_s - t0,
        "rtf_whole_run": recorder.steps * cfg.step_s / wall,
    }


def sumo_costs(agents: int, steps: int) -> dict:
    """Bare SUMO steps and bridge steps (Host pushed, snapshot, contacts) of the same scene."""
    cfg = config_from_dict({}, [f"agents.count={agents}"])
    scene = prepare(cfg)
    car = initial_car(scene)
    road = scene.road
    s, d = scene.host.s_m, float(road.lanes_at(scene.host.s_m)[0][scene.host.lane_index])
    v = 18.0

    def pose(s_m: float) -> HostPose:
        x, y = road.point(s_m, d)
        return HostPose(float(x), float(y), float(road.tangent_yaw(s_m)), v)

    with open_bridge(scene, horizon_s=3600) as bridge:
        bridge.start(HostPose(car.x_m, car.y_m, car.yaw_rad, car.ground_speed_mps))
        poses = [pose(s + v * cfg.step_s * (k + 1)) for k in range(steps)]
        t0 = time.perf_counter()
        for p in poses:
            bridge.step(p)
        bridged = (time.perf_counter() - t0) / steps
        t0 = time.perf_counter()
        for _ in range(steps):
            bridge.bare_step()
        bare = (time.perf_counter() - t0) / steps
    return {"bare_us": bare * 1e6, "bridge_us": bridged * 1e6, "step_s": cfg.step_s}


def run(seconds: float, repeats: int, agents: int = 20) -> dict:
    import torch

    torch.set_num_threads(1)  # one core, as the target says
    rows: dict[str, list[float]] = {}
    startup: dict[str, list[float]] = {}
    steps = int(seconds * 30)
    for _ in range(repeats):
        sumo = sumo_costs(agents, steps)
        rows.setdefault("bare SUMO", []).append(sumo["bare_us"])
        rows.setdefault("bridge step", []).append(sumo["bridge_us"])
        base = [f"agents.count={agents}", "controller.kind=a1a8"]
        loops = {"loop, oracle": [*base, "perception.kind=oracle"]}
        if SHIPPED.is_file():
            loops["loop, CNN 15 Hz"] = [
                *base,
                "perception.kind=cnn",
                f"perception.checkpoint={SHIPPED}",
            ]
        for name, overrides in loops.items():
            cost = loop_cost(overrides, seconds)
            rows.setdefault(name, []).append(cost["step_us"])
            startup.setdefault(name, []).append(cost["startup_s"])
    step_s = 1 / 30
    out = {}
    for name, values in rows.items():
        us = statistics.median(values)
        out[name] = {"step_us": us, "rtf": step_s / (us * 1e-6), "repeats": len(values)}
    bare = out["bare SUMO"]["step_us"]
    for row in out.values():
        row["x_bare"] = row["step_us"] / bare
    for name, values in startup.items():
        out[name]["startup_s"] = statistics.median(values)
    return {"agents": agents, "seconds": seconds, "rows": out}


def report(result: dict) -> None:
    print(f"closed loop, {result['agents']} agents, medians of {result['seconds']:g} s runs "
          "(steady per-step cost; start-up before the first step apart)")  # fmt: skip
    print(f"{'':<18}{'µs/step':>10}{'× bare':>8}{'× real time':>13}{'start-up s':>12}")
    for name, r in result["rows"].items():
        up = f"{r['startup_s']:>12.2f}" if "startup_s" in r else ""
        print(f"{name:<18}{r['step_us']:>10.0f}{r['x_bare']:>8.2f}{r['rtf']:>13.1f}{up}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0, help="simulated s per run")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json")
    args = parser.parse_args()
    result = run(args.seconds, args.repeats)
    report(result)
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
