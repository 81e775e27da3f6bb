"""The bridge's per-step cost (Host push + SUMO step + snapshot + contact check) against bare
SUMO stepping of the same scene, measured in one run, for 0, 20, 40 and 80 agents; and the
floor under it: SUMO's step after the Host's push alone (moveToXY, setSpeed; nothing read).

    python -m benchmarks.bridge_bench [--steps 600] [--repeats 7] [--json out.json]

Blocks of bare steps and bridge steps alternate in one SUMO session, so both see the same
traffic and the same machine load; every figure is the median over the blocks, the ratio the
median of each bridge block's (and each push-only block's) to the bare block after it. Costs
are wall-clock time and this process's CPU time (time.process_time), the better estimate on a
busy machine.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

from cosim.bridge import HostPose
from cosim.experiment.config import config_from_dict
from cosim.experiment.scene import open_bridge, prepare


def measure(agents: int, steps: int, repeats: int, lateral_resolution_m: float) -> dict:
    cfg = config_from_dict(
        {}, [f"agents.count={agents}", f"sumo.lateral_resolution_m={lateral_resolution_m}"]
    )
    scene = prepare(cfg)
    road = scene.road
    speed = 18.0
    s = scene.host.s_m
    lane_d = float(road.lanes_at(s)[0][scene.host.lane_index])

    def pose(s_m: float) -> HostPose:
        x, y = road.point(s_m, lane_d)
        return HostPose(float(x), float(y), float(road.tangent_yaw(s_m)), speed)

    bare: dict[str, list[float]] = {"wall": [], "cpu": []}
    bridged: dict[str, list[float]] = {"wall": [], "cpu": []}
    pushed: dict[str, list[float]] = {"wall": [], "cpu": []}

    def block(samples: dict[str, list[float]], fn, items) -> None:
        t0, c0 = time.perf_counter(), time.process_time()
        for item in items:
            fn(item)
        samples["wall"].append((time.perf_counter() - t0) / steps)
        samples["cpu"].append((time.process_time() - c0) / steps)

    with open_bridge(scene, horizon_s=3600) as bridge:
        bridge.start(pose(s))
        for _ in range(60):  # let the traffic settle
            s += speed * cfg.step_s
            bridge.step(pose(s))
        for _ in range(repeats):
            poses = [pose(s + speed * cfg.step_s * (k + 1)) for k in range(steps)]
            block(bridged, bridge.step, poses)
            s += speed * cfg.step_s * steps
            poses = [pose(s + speed * cfg.step_s * (k + 1)) for k in range(steps)]
            block(pushed, bridge.bare_step, poses)
            s += speed * cfg.step_s * steps
            block(bare, lambda _: bridge.bare_step(), range(steps))
            s += speed * cfg.step_s * steps  # the Host stood still in SUMO: jump it on
    out: dict[str, float] = {"agents": agents}
    for clock in ("wall", "cpu"):
        out[f"bare_{clock}_us"] = statistics.median(bare[clock]) * 1e6
        out[f"bridge_{clock}_us"] = statistics.median(bridged[clock]) * 1e6
        out[f"push_{clock}_us"] = statistics.median(pushed[clock]) * 1e6
        ratios = [r / b for r, b in zip(bridged[clock], bare[clock])]
        out[f"{clock}_ratio"] = statistics.median(ratios)
        floors = [r / b for r, b in zip(pushed[clock], bare[clock])]
        out[f"push_{clock}_ratio"] = statistics.median(floors)
    return out


def report(rows: list[dict]) -> None:
    print("bridge step vs bare SUMO (µs per 0.033 s step; ratio: median over block pairs); "
          "push only: the Host pushed, nothing read (the bridge step's floor)")  # fmt: skip
    print(f"{'':>8}{'wall µs':>24}{'× bare':>16}{'CPU µs':>24}{'× bare':>16}")
    print(f"{'agents':>8}{'bare':>8}{'push':>8}{'bridge':>8}{'push':>8}{'bridge':>8}"
          f"{'bare':>8}{'push':>8}{'bridge':>8}{'push':>8}{'bridge':>8}")  # fmt: skip
    for r in rows:
        cells = [f"{r['agents']:>8}"]
        for clock in ("wall", "cpu"):
            cells += [f"{r[f'{k}_{clock}_us']:>8.0f}" for k in ("bare", "push", "bridge")]
            cells += [f"{r[f'push_{clock}_ratio']:>8.2f}", f"{r[f'{clock}_ratio']:>8.2f}"]
        print("".join(cells))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=600)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--agents", type=int, nargs="*", default=[0, 20, 40, 80])
    parser.add_argument("--lateral-resolution", type=float, default=0.8)
    parser.add_argument("--json")
    args = parser.parse_args()
    rows = [measure(n, args.steps, args.repeats, args.lateral_resolution) for n in args.agents]
    report(rows)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=2)


if __name__ == "__main__":
    main()
