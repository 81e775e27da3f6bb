"""Camera rendering speed on one core: frames/s vs image size and vs cars in view.

    python -m benchmarks.render_bench [--json PATH] [--repeats N] [--frames N]

Scenes: the shipped `test` track's start straight, the Host in the middle lane (d jittered
over frames), agents spread over the three lanes 10-150 m ahead (all in view). Each repeat
renders `frames` different snapshots; frames/s is the median over repeats of wall-clock time,
and also of this process's CPU time (time.process_time): on a shared, busy machine the CPU-time
figure is the better estimate of the uncontended one-core cost.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time
from pathlib import Path

import cv2
import numpy as np

from cosim.camera.appearance import random_appearance
from cosim.camera.model import CameraConfig
from cosim.camera.video import birdseye_view, composite_frame
from cosim.experiment.gallery import place
from cosim.render import render
from cosim.road.build import road_from_net
from cosim.road.road import Road
from cosim.sim.state import Snapshot

SIZES = ((140, 105), (280, 210), (640, 480), (1280, 960))
CAR_COUNTS = (0, 5, 20, 40)


def scenes(road: Road, cars: int, count: int = 24, s0_m: float = 100.0) -> list[Snapshot]:
    """`count` snapshots with `cars` agents in view ahead of a Host moving along the road."""
    rng = np.random.default_rng(cars)
    out = []
    for k in range(count):
        s = s0_m + 2.0 * k
        host = place(road, "host", s, float(rng.uniform(-0.8, 0.8)))
        ahead = np.sort(rng.uniform(10.0, 150.0, cars))
        lanes = rng.choice([-4.0, 0.0, 4.0], cars)
        agents = tuple(place(road, f"a{i}", s + a, d) for i, (a, d) in enumerate(zip(ahead, lanes)))
        out.append(Snapshot(t_s=0.1 * k, step=k, host=host, agents=agents, collisions=()))
    return out


def measure(fn, snaps: list, repeats: int) -> dict[str, float]:
    """Median frames/s of fn(item) over `repeats` passes over `snaps`: wall clock and CPU."""
    for s in snaps[:3]:
        fn(s)  # warm the caches
    wall, cpu = [], []
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        for s in snaps:
            fn(s)
        wall.append((time.perf_counter() - t0) / len(snaps))
        cpu.append((time.process_time() - c0) / len(snaps))
    w, c = statistics.median(wall), statistics.median(cpu)
    return {
        "fps_median": 1.0 / w,
        "fps_cpu_median": 1.0 / c,
        "ms_median": w * 1e3,
        "ms_cpu_median": c * 1e3,
    }


def run(repeats: int, frames: int) -> dict:
    from cosim.road.net import resolve_network

    cv2.setNumThreads(1)
    road = road_from_net(resolve_network("test"))
    results: dict = {
        "machine": {
            "cpu": platform.processor() or platform.machine(),
            "cores_used": 1,
            "loadavg": os.getloadavg()[0],
            "opencv": cv2.__version__,
        }
    }
    traffic = scenes(road, 20, frames)

    def cam_fn(camera: CameraConfig, appearance=None):
        return lambda s: render(s, road, camera, appearance)

    results["pixels_20_cars"] = {
        f"{w}x{h}": measure(cam_fn(CameraConfig(width_px=w, height_px=h)), traffic, repeats)
        for w, h in SIZES
    }
    results["cars_280x210"] = {
        str(n): measure(cam_fn(CameraConfig()), scenes(road, n, frames), repeats)
        for n in CAR_COUNTS
    }
    small, full = CameraConfig(width_px=140, height_px=105), CameraConfig()
    results["cnn_input_140x105"] = {
        "render_direct": measure(cam_fn(small), traffic, repeats),
        "render_280x210_then_resize": measure(
            lambda s: cv2.resize(render(s, road, full), (140, 105), interpolation=cv2.INTER_AREA),
            traffic,
            repeats,
        ),
    }
    looks = [random_appearance(k) for k in range(len(traffic))]
    pairs = list(zip(traffic, looks))
    results["randomised_280x210"] = measure(
        lambda p: render(p[0], road, full, p[1]), pairs, repeats
    )
    results["video_frame"] = measure(
        lambda s: composite_frame(render(s, road, full), birdseye_view(s, road), None, None),
        traffic,
        max(3, repeats // 3),
    )
    return results


def report(r: dict) -> None:
    m = r["machine"]
    print(f"render benchmark: 1 core, OpenCV {m['opencv']}, load average {m['loadavg']:.1f}")
    head = "fps (wall)  fps (CPU)  ms/frame (CPU)"

    def line(name: str, v: dict) -> None:
        print(
            f"  {name:<30} {v['fps_median']:8.0f}   {v['fps_cpu_median']:8.0f}"
            f"   {v['ms_cpu_median']:8.3f}"
        )

    print(f"\nimage size, 20 cars in view     {head}")
    for size, v in r["pixels_20_cars"].items():
        line(size, v)
    print(f"\ncars in view, 280x210           {head}")
    for n, v in r["cars_280x210"].items():
        line(n, v)
    print(f"\nCNN input 140x105, 20 cars      {head}")
    for name, v in r["cnn_input_140x105"].items():
        line(name, v)
    print(f"\nother, 280x210, 20 cars         {head}")
    line("randomised look per frame", r["randomised_280x210"])
    line("video frame (camera+bev+bars)", r["video_frame"])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", type=Path, help="also write the numbers to this JSON file")
    ap.add_argument("--repeats", type=int, default=15, help="passes per measurement (median)")
    ap.add_argument("--frames", type=int, default=24, help="distinct snapshots per pass")
    args = ap.parse_args()
    results = run(args.repeats, args.frames)
    report(results)
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
