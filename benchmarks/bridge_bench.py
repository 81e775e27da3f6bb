"""The bridge's per-step cost (Host push + SUMO step + snapshot + contact check) against bare
SUMO stepping of the same scene, measured in one run, for 0, 20, 40 and 80 agents.

    python -m benchmarks.bridge_bench [--steps 600] [--repeats 7] [--json out.json]

Blocks of bare steps and bridge steps alternate in one SUMO session, so both see the same
traffic and the same machine load; every figure is the median over the blocks.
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

    bare, bridged = [], []
    with open_bridge(scene, horizon_s=3600) as bridge:
        bridge.start(pose(s))
        for _ in range(60):  # let the traffic settle
            s += speed * cfg.step_s
            bridge.step(pose(s))
        poses = []
        for _ in range(repeats):
            poses = [pose(s + speed * cfg.step_s * (k + 1)) for k in range(steps)]
            t0 = time.perf_counter()
            for p in poses:
                bridge.step(p)
            bridged.append((time.perf_counter() - t0) / steps)
            s += speed * cfg.step_s * steps
            t0 = time.perf_counter()
            for _ in range(steps):
                bridge.bare_step()
            bare.append((time.perf_counter() - t0) / steps)
            s += speed * cfg.step_s * steps  # the Host stood still in SUMO: jump it on
    b, r = statistics.median(bare), statistics.median(bridged)
    return {"agents": agents, "bare_us": b * 1e6, "bridge_us": r * 1e6, "ratio": r / b}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=600)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--agents", type=int, nargs="*", default=[0, 20, 40, 80])
    parser.add_argument("--lateral-resolution", type=float, default=0.8)
    parser.add_argument("--json")
    args = parser.parse_args()
    rows = [measure(n, args.steps, args.repeats, args.lateral_resolution) for n in args.agents]
    print(f"{'agents':>6} {'bare SUMO µs':>13} {'bridge µs':>10} {'ratio':>6}")
    for row in rows:
        print(f"{row['agents']:>6} {row['bare_us']:>13.1f} {row['bridge_us']:>10.1f} "
              f"{row['ratio']:>6.2f}")  # fmt: skip
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=2)


if __name__ == "__main__":
    main()
