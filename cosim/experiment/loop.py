"""One run: drive the Host through a prepared scene, step by step, and write its results.

The step loop, decide-then-move (nothing sees a half-updated world):
  1. observe   the Snapshot of the previous SUMO step and its ground truth (computed once and
               handed on); perception at its own rate, the opponents sensor
  2. decide    the driver turns the Observation into a HostCommand (state in, state out)
  3. move      the Host's car model integrates the command over one step
  4. step      the bridge pushes the Host's pose to SUMO and advances SUMO: a new Snapshot
  5. record    metrics, contacts, trajectories, frames
Everything that can be wrong with the input is checked before SUMO starts (cosim.experiment
.scene.prepare); a run's folder is written atomically, so a killed run leaves no half-written
result.
"""

from __future__ import annotations

import contextlib
import time
from pathlib import Path
from typing import Protocol

import cv2

from cosim.atomic import atomic_output, check_output, claim_output
from cosim.bridge import HostPose, SimulationError
from cosim.controller.base import LaneLayout, Observation
from cosim.controller.perturb import Perturbed
from cosim.controller.registry import DRIVERS, make_driver
from cosim.experiment.config import RunConfig
from cosim.experiment.recording import RUN_OUTPUTS, Recorder
from cosim.experiment.scene import Scene, initial_car, open_bridge, prepare, resolve_checkpoint
from cosim.experiment.video import Video
from cosim.perception.seam import Perceived, RateLimited
from cosim.road.road import Road
from cosim.sensing.affordance import GroundTruth, ground_truth
from cosim.sensing.opponents import opponents
from cosim.sim import vehicle
from cosim.sim.state import HostCommand, Snapshot
from cosim.units import KMH_PER_MPS

LOST_MARGIN_M = 8.0  # the Host is lost once this far outside the carriageway


class StepRecorder(Protocol):
    """Where the loop's steps go: a run's Recorder (metrics), collection's FrameRecorder
    (labelled frames) or a benchmark's (nothing)."""

    def path(self, name: str) -> Path | None:
        """Where the run's file `name` goes (sumo.log, camera.mp4); None: it is not kept."""
        ...

    def record(
        self, snap: Snapshot, truth: GroundTruth, car: vehicle.CarState, command: HostCommand
    ) -> None:
        """One step: the Snapshot after it, its ground truth and the command that led to it."""
        ...


def make_perception(cfg: RunConfig, road: Road) -> RateLimited:
    """The perception seam: the Host's indicators at perception.rate_hz, the last estimate
    held in between."""
    if cfg.perception.kind == "cnn":
        from cosim.perception.cnn import CnnEstimator  # loads torch: only for a CNN

        estimate = CnnEstimator(resolve_checkpoint(cfg.perception.checkpoint), road)
    else:
        from cosim.perception.oracle import OracleEstimator

        estimate = OracleEstimator(cfg.perception.noise, cfg.seed)
    return RateLimited(estimate, cfg.perception.rate_hz)


class DynamicError:
    """dMAE: the mean absolute error, over every step, of the indicators the controller acts
    on (held between perception frames) against the truth of that step (the paper's Table 3)."""

    def __init__(self, fourteen: bool) -> None:
        self.fourteen = fourteen
        self.sums: dict[str, float] = {}
        self.steps = 0

    def add(self, perceived: Perceived, truth: GroundTruth) -> None:
        if self.fourteen or perceived.five is None:
            est, true = perceived.fourteen, truth.fourteen
        else:
            est, true = perceived.five, truth.five
        exact = true.as_dict()
        for name, value in est.as_dict().items():
            if name != "fast":
                self.sums[name] = self.sums.get(name, 0.0) + abs(value - exact[name])
        self.steps += 1

    def result(self) -> dict[str, float]:
        return {k: v / max(self.steps, 1) for k, v in self.sums.items()}


def _pose(car: vehicle.CarState) -> HostPose:
    return HostPose(car.x_m, car.y_m, car.yaw_rad, car.ground_speed_mps)


def simulate(scene: Scene, recorder: StepRecorder) -> dict:
    """Drive the Host through the scene; returns the run's summary for metrics.json."""
    cfg, road = scene.config, scene.road
    car_params = cfg.host.car
    max_speed = cfg.host.max_speed_kmh / KMH_PER_MPS
    # One core per run (sweeps run one process per core): at these image sizes OpenCV's
    # thread pool only adds hand-offs, and its idle threads slow the CNN beside it (measured:
    # render 0.87 -> 0.51 ms, predict 1.40 -> 0.98 ms at 140x105).
    cv2.setNumThreads(1)
    driver = make_driver(cfg.controller.kind, cfg.controller.params, cfg.seed)
    if cfg.controller.perturb.every_s > 0:
        driver = Perturbed(driver, cfg.controller.perturb, cfg.seed)
    perception = make_perception(cfg, road)
    errors = DynamicError(fourteen=DRIVERS[cfg.controller.kind].reads == "deepdriving14")
    video_path = recorder.path("camera.mp4") if cfg.output.video else None
    video = Video(video_path, cfg, road, perception) if video_path is not None else None
    car = initial_car(scene)
    distance, end = 0.0, "timeout"
    bridge = open_bridge(scene, recorder.path("sumo.log"))
    # The video is closed however the run ends: a failed run keeps a playable video of it.
    with bridge, contextlib.closing(video) if video is not None else contextlib.nullcontext():
        snap = bridge.start(_pose(car))
        truth = ground_truth(snap, road)
        lanes = LaneLayout.at(road, snap.host.s_m)
        obs = Observation(snap.t_s, snap, road, car, car_params, max_speed, lanes)
        state = driver.initial_state(obs)
        recorder.record(snap, truth, car, HostCommand())
        while True:
            # 1. observe: perceived indicators (held between perception frames), opponents
            perceived = perception.observe(snap, truth)
            errors.add(perceived, truth)
            if video is not None:
                video.add(snap, perceived, truth)
            readings = opponents(snap, road, cfg.sensors.range_m, cfg.sensors.noise, cfg.seed)
            obs = Observation(
                snap.t_s, snap, road, car, car_params, max_speed, lanes,
                indicators=perceived.five, dd_indicators=perceived.fourteen, opponents=readings,
            )  # fmt: skip
            # 2. decide
            command, state = driver.decide(obs, state)
            # 3. move
            car = vehicle.step(car_params, car, command, cfg.step_s)
            # 4. step SUMO
            previous_s = snap.host.s_m
            snap = bridge.step(_pose(car))
            truth = ground_truth(snap, road)
            lanes = LaneLayout.at(road, snap.host.s_m)
            # 5. record
            recorder.record(snap, truth, car, command)
            distance += float(road.ds_between(previous_s, snap.host.s_m))
            host = snap.host
            i = int(road.index(host.s_m))
            left, right = road.left_border_m[i], road.right_border_m[i]
            if not right - LOST_MARGIN_M <= host.d_m <= left + LOST_MARGIN_M:
                end = "left_road"
                break
            if cfg.duration_s is not None:
                if snap.t_s >= cfg.duration_s:
                    end = "duration"
                    break
            elif distance >= scene.target_distance_m:
                end = "laps" if road.closed else "route_end"
                break
            if snap.t_s >= scene.horizon_s:
                break
    return {
        "end_reason": end,
        "host_distance_m": distance,
        "laps": distance / road.length_m,
        "dmae": errors.result(),
    }


def run(cfg: RunConfig, out_dir: str | Path) -> dict:
    """Run one experiment into out_dir (written atomically); returns metrics.json's content.

    Bad input raises (ConfigError, RouteError, TrafficError, OutputError: out_dir is not a
    run's folder, cannot be written, or another run is writing it) before anything is written;
    a SUMO failure mid-run is reported as status "failed" with its reason.
    """
    check_output(out_dir, RUN_OUTPUTS)
    scene = prepare(cfg)
    wall0 = time.perf_counter()
    with claim_output(out_dir, RUN_OUTPUTS), atomic_output(out_dir) as tmp:
        recorder = Recorder(tmp, cfg, scene.road)
        try:
            summary = simulate(scene, recorder)
            status, error = "ok", None
        except SimulationError as err:
            summary, status, error = {}, "failed", str(err)
        wall = time.perf_counter() - wall0
        metrics = recorder.finish(status, error, summary, wall, scene)
    return metrics
