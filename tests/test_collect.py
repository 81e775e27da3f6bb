"""Collection of a few frames: a dataset that describes itself and loads back identically."""

from __future__ import annotations

import json

import numpy as np
import pytest

from cosim.collect import collect, episodes, load_collect_config

TINY = [
    "tracks=[oval]",
    "frame_every=6",
    "shard_size=8",
    "camera={width_px: 64, height_px: 48}",
    "scenarios={zigzag: {duration_s: 3, lane_hop_period_s: 1},"
    " follow: {duration_s: 3, agents: 1, behaviours: {leader: 1}, lead_gap_m: 12,"
    " lane_change: false}}",
]


@pytest.mark.slow
def test_collected_frames_load_back_identically(tmp_path) -> None:
    from cosim.perception.dataset import FrameDataset, read_labels, read_manifest

    cfg = load_collect_config(None, TINY)
    out = collect(cfg, tmp_path / "data", progress=False)
    manifest = read_manifest(out)
    assert manifest["count"] == 2 * 15 and manifest["channel_order"] == "BGR"
    assert manifest["tracks"] == ["oval"] and manifest["scenarios"] == ["follow", "zigzag"]
    assert (manifest["height"], manifest["width"]) == (48, 64)
    labels = read_labels(out)
    assert len(labels["angle"]) == 30
    follow = np.asarray(labels["scenario"]) == "follow"
    assert (np.asarray(labels["d2"])[follow] < 20).all()  # the lead car is right ahead
    frames = np.concatenate([np.load(out / s["file"]) for s in manifest["shards"]])
    data = FrameDataset(out, indicator_set="paper5")
    assert len(data) == 30
    assert np.array_equal(data.frame(7), frames[7])


@pytest.mark.slow
def test_a_killed_collection_resumes_without_losing_finished_episodes(tmp_path) -> None:
    cfg = load_collect_config(None, TINY)
    whole = collect(cfg, tmp_path / "whole", progress=False)
    part = tmp_path / "part"
    collect(cfg, part, progress=False)
    # Forget the second episode as if the process had died in it, leaving a stray shard.
    progress = json.loads((part / "episodes.json").read_text())
    progress["episodes"] = progress["episodes"][:1]
    progress["shards"] = 2
    (part / "episodes.json").write_text(json.dumps(progress))
    (part / "manifest.json").unlink()
    collect(cfg, part, progress=False)
    a = (whole / "labels.csv").read_text()
    b = (part / "labels.csv").read_text()
    assert a == b


def test_episode_plan_is_deterministic() -> None:
    cfg = load_collect_config(None, ["tracks=[oval, esses]"])
    a, b = episodes(cfg), episodes(cfg)
    assert [e.key for e in a] == [e.key for e in b]
    assert len(a) == 2 * sum(s.runs_per_track for s in cfg.scenarios.values())
    assert a[0].run == b[0].run


def test_start_lanes_cycle_over_a_scenarios_runs() -> None:
    cfg = load_collect_config(
        None,
        ["tracks=[oval]", "scenarios={side: {runs_per_track: 3, start_lanes: [0, 2], "
         "wander_period_s: 4}}"],
    )  # fmt: skip
    assert [e.run.host.start_lane for e in episodes(cfg)] == [0, 2, 0]
    assert episodes(cfg)[0].run.controller.autopilot.zigzag_period_s == 4.0
    default = load_collect_config(None, ["tracks=[oval]", "scenarios={z: {}}"])
    assert episodes(default)[0].run.host.start_lane == -1  # the middle lane
