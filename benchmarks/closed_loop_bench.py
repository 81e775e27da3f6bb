"""The closed loop's speed as ratios to bare SUMO stepping of the same scene, in one run.

    python -m benchmarks.closed_loop_bench [--seconds 20] [--repeats 5] [--json out.json]

Rows: bare SUMO steps, bridge steps (Host pushed, snapshot, contacts), the loop's floor (SUMO
steps with the Host pushed and the camera + CNN at 15 Hz, nothing else: what no loop goes
below), the whole loop with oracle perception, and with the shipped CNN at 15 Hz (SUMO's
0.033 s steps) on each runtime (`perception.runtime`: opencv on its ONNX export, torch on the
checkpoint). One repeat runs every row once, in an order that alternates between repeats,
each right after a block of bare steps of the same scene: a row's ratio is to that block (the
bridge's to the bare steps of its own SUMO run), and the median over repeats is reported. On
a busy machine the speed of a core moves by 2x within a minute, so only such adjacent blocks
compare. Costs are per step, in wall-clock time and in this process's CPU time
(time.process_time: everything runs on one thread, so on a busy machine CPU time is the better
estimate of the uncontended cost).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import tempfile
import time
from pathlib import Path

from cosim.bridge import HostPose
from cosim.experiment.config import config_from_dict
from cosim.experiment.loop import simulate
from cosim.experiment.scene import initial_car, open_bridge, prepare
from cosim.paths import REPO_ROOT

SHIPPED = REPO_ROOT / "models" / "compact.pt"
# The row of what no CNN loop can go below: SUMO's step with the Host pushed, and a frame
# rendered and inferred at the perception's rate; nothing else (no snapshot, control, car).
FLOOR = "floor: SUMO + camera + CNN"


class NullRecorder:
    """Records nothing but the time of each step: the loop's own cost, without output."""

    def __init__(self, duration_s: float) -> None:
        self.duration_s = duration_s
        self.steps = 0
        self.first = self.last = (0.0, 0.0)

    def path(self, name: str) -> Path:
        return Path(os.devnull)

    def record(self, snap, truth, car, command) -> None:
        # The first record comes after SUMO has started and the perception is set up; the
        # CPU clock is read only then and at the last step (a read costs ~1.5 µs).
        if not self.steps:
            self.first = (time.perf_counter(), time.process_time())
        elif snap.t_s >= self.duration_s - 1e-9:
            self.last = (time.perf_counter(), time.process_time())
        self.steps += 1


def loop_cost(overrides: list[str], seconds: float) -> dict:
    """`simulate` for `seconds` of simulated driving: the steady per-step cost (first to last
    step), wall and CPU, and the set-up before the first step (SUMO, the perception)."""
    cfg = config_from_dict({}, [*overrides, f"duration_s={seconds}", "output.plot=false"])
    scene = prepare(cfg)
    recorder = NullRecorder(seconds)
    t0 = time.perf_counter()
    simulate(scene, recorder)
    n = max(recorder.steps - 1, 1)
    return {
        "wall_us": (recorder.last[0] - recorder.first[0]) / n * 1e6,
        "cpu_us": (recorder.last[1] - recorder.first[1]) / n * 1e6,
        "setup_s": recorder.first[0] - t0,
    }


def sumo_costs(
    agents: int, steps: int, bridged: bool = True, checkpoint: Path | None = None
) -> dict[str, dict[str, float]]:
    """Bare SUMO steps, after bridge steps of the same session when `bridged` (wall and CPU
    µs per step); with `checkpoint`, first the loop's floor (FLOOR): bare steps with the Host
    pushed, and a camera frame rendered and run through the CNN (OpenCV) at the perception's
    rate, of a Snapshot taken before the block. The scene's traffic settles for 30 steps."""
    cfg = config_from_dict({}, [f"agents.count={agents}"])
    scene = prepare(cfg)
    car = initial_car(scene)
    road = scene.road
    s, d = scene.host.s_m, float(road.lanes_at(scene.host.s_m)[0][scene.host.lane_index])
    v = 18.0

    def pose(s_m: float) -> HostPose:
        x, y = road.point(s_m, d)
        return HostPose(float(x), float(y), float(road.tangent_yaw(s_m)), v)

    def timed(fn, items) -> dict[str, float]:
        t0, c0 = time.perf_counter(), time.process_time()
        for item in items:
            fn(item)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        return {"wall_us": wall / steps * 1e6, "cpu_us": cpu / steps * 1e6}

    out = {}
    with open_bridge(scene, horizon_s=3600) as bridge:
        bridge.start(HostPose(car.x_m, car.y_m, car.yaw_rad, car.ground_speed_mps))
        for _ in range(30):
            bridge.bare_step()
        if checkpoint is not None:
            from cosim.perception.cnn import checkpoint_camera, load_predictor
            from cosim.render import render

            predictor = load_predictor(checkpoint)
            camera = checkpoint_camera(predictor.meta, checkpoint)
            snap = bridge.step(pose(s))
            every = max(1, round(1.0 / (cfg.perception.rate_hz * cfg.step_s)))
            poses = [pose(s + v * cfg.step_s * (k + 1)) for k in range(steps)]

            def floor_step(k: int) -> None:
                bridge.bare_step(poses[k])
                if k % every == 0:
                    predictor.predict(render(snap, road, camera))

            out[FLOOR] = timed(floor_step, range(steps))
            s += v * cfg.step_s * steps
        if bridged:
            poses = [pose(s + v * cfg.step_s * (k + 1)) for k in range(steps)]
            out["bridge step"] = timed(bridge.step, poses)
        out["bare SUMO"] = timed(lambda _: bridge.bare_step(), range(steps))
    return out


def exported_shipped(folder: Path) -> Path | None:
    """The shipped checkpoint with a current ONNX export beside it: models/ when it has one,
    else a copy in `folder` exported there (so the run neither warns nor exports in memory)."""
    if not SHIPPED.is_file():
        return None
    from cosim.perception.cnn import exported_model

    beside = SHIPPED.with_suffix(".onnx")
    if beside.is_file():
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("error")
            try:
                exported_model(SHIPPED)
                return SHIPPED
            except UserWarning:
                pass  # a stale export: make a current one below
    from cosim.perception.export import export_onnx

    copy = folder / SHIPPED.name
    shutil.copy(SHIPPED, copy)
    export_onnx(copy)
    return copy


def run(seconds: float, repeats: int, agents: int = 20) -> dict:
    import cv2
    import torch

    torch.set_num_threads(1)  # one core, as the target says
    cv2.setNumThreads(1)  # as the run loop sets it (the floor row runs outside the loop)
    samples: dict[str, dict[str, list[float]]] = {}
    setup: dict[str, list[float]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        checkpoint = exported_shipped(Path(tmp))
        base = [f"agents.count={agents}", "controller.kind=a1a8"]
        loops = {"loop, oracle": [*base, "perception.kind=oracle"]}
        if checkpoint is not None:
            cnn = [*base, "perception.kind=cnn", f"perception.checkpoint={checkpoint}"]
            for runtime in ("opencv", "torch"):
                loops[f"loop, CNN 15 Hz, {runtime}"] = [*cnn, f"perception.runtime={runtime}"]
        steps = int(min(seconds, 10.0) / config_from_dict({}).step_s)
        for r in range(repeats):
            costs = sumo_costs(agents, steps)
            names = list(loops) if r % 2 == 0 else list(reversed(loops))
            ratios = {"bare SUMO": costs["bare SUMO"], "bridge step": costs["bridge step"]}
            bares = {"bridge step": costs["bare SUMO"], "bare SUMO": costs["bare SUMO"]}
            if checkpoint is not None:
                floor = sumo_costs(agents, steps, bridged=False, checkpoint=checkpoint)
                ratios[FLOOR], bares[FLOOR] = floor[FLOOR], floor["bare SUMO"]
            for name in names:
                bares[name] = sumo_costs(agents, steps, bridged=False)["bare SUMO"]
                cost = loop_cost(loops[name], seconds)
                setup.setdefault(name, []).append(cost.pop("setup_s"))
                ratios[name] = cost
            for name, cost in ratios.items():
                row = samples.setdefault(name, {})
                for clock in ("wall", "cpu"):
                    key = f"{clock}_us"
                    row.setdefault(key, []).append(cost[key])
                    row.setdefault(f"{clock}_x_bare", []).append(cost[key] / bares[name][key])
    rows = {}
    for name, row in samples.items():
        rows[name] = {key: statistics.median(values) for key, values in row.items()}
        rows[name]["repeats"] = len(row["wall_us"])
        if name in setup:
            rows[name]["setup_s"] = statistics.median(setup[name])
    return {"agents": agents, "seconds": seconds, "rows": rows}


def report(result: dict) -> None:
    print(f"closed loop, {result['agents']} agents, {result['seconds']:g} s runs: medians over "
          "repeats; × bare: to the bare SUMO block just before")  # fmt: skip
    print(f"{'':<26}{'wall µs':>9}{'× bare':>8}{'CPU µs':>9}{'× bare':>8}{'set-up s':>10}")
    for name, r in result["rows"].items():
        up = f"{r['setup_s']:>10.2f}" if "setup_s" in r else ""
        print(f"{name:<26}{r['wall_us']:>9.0f}{r['wall_x_bare']:>8.2f}"
              f"{r['cpu_us']:>9.0f}{r['cpu_x_bare']:>8.2f}{up}")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=20.0, help="simulated s per run")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--json")
    args = parser.parse_args()
    result = run(args.seconds, args.repeats)
    report(result)
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
