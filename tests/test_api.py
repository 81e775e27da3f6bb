"""The Python API at the package's top level: load_config, run and sweep (cosim.api)."""

from __future__ import annotations

from pathlib import Path

import pytest

import cosim
from cosim.config.io import ConfigError

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
SHORT = {"laps": 0.02, "agents": {"count": 2}, "perception": {"kind": "oracle"}}


def test_load_config_takes_a_file_a_mapping_or_a_config_with_overrides(tmp_path) -> None:
    path = tmp_path / "exp.yaml"
    path.write_text("laps: 0.5\nagents: {count: 7, min_gap_m: 20}\n")
    cfg = cosim.load_config(path, agents={"count": 3}, seed=4)
    # a section's mapping changes only the keys it names
    assert (cfg.laps, cfg.agents.count, cfg.agents.min_gap_m, cfg.seed) == (0.5, 3, 20.0, 4)
    assert cosim.load_config(cfg) == cfg
    assert cosim.load_config(cfg, **{"agents.count": 9}).agents.count == 9
    assert cosim.load_config({"laps": 2}).laps == 2.0
    assert cosim.load_config() == cosim.RunConfig()


@pytest.mark.parametrize(
    ("args", "overrides", "message"),
    [
        ((), {"agents": {"cout": 3}}, "agents.cout: unknown key"),
        ((), {"lapz": 1}, "lapz: unknown key"),
        ((), {"agents": {"count": -1}}, "agents.count: expected a value >= 0"),
        (("no_such_file.yaml",), {}, "no_such_file.yaml: no such file"),
        ((3,), {}, "config: expected a file, a mapping or a RunConfig"),
    ],
)
def test_bad_input_is_the_commands_one_line_error(args, overrides, message) -> None:
    with pytest.raises(ConfigError, match=message):
        cosim.load_config(*args, **overrides)


@pytest.mark.slow
def test_run_returns_the_metrics_and_keeps_nothing_without_out(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    metrics = cosim.run(None, **SHORT)
    assert metrics["status"] == "ok" and metrics["laps"] >= 0.02
    assert list(tmp_path.iterdir()) == []
    out = tmp_path / "run"
    again = cosim.run(None, out=out, **SHORT)
    assert (out / "metrics.json").is_file()
    drop = ("wall_time_s", "steps_per_s")
    assert {k: v for k, v in again.items() if k not in drop} == {
        k: v for k, v in metrics.items() if k not in drop
    }


@pytest.mark.slow
def test_run_with_a_plugin_driver(monkeypatch) -> None:
    monkeypatch.syspath_prepend(str(EXAMPLES))
    metrics = cosim.run(
        None, **SHORT, controller={"kind": "keep_lane:KeepLane", "params": {"speed_kmh": 50}}
    )
    assert metrics["status"] == "ok" and metrics["controller"] == "keep_lane:KeepLane"
    assert metrics["max_speed_kmh"] < 52


@pytest.mark.slow
def test_sweep_runs_every_point_and_returns_their_metrics(tmp_path) -> None:
    path = tmp_path / "sweep.yaml"
    path.write_text("set: {laps: 0.02, agents: {count: 0}}\ngrid: {seed: [0, 1]}\n")
    results = cosim.sweep(path, tmp_path / "out", workers=1, controller={"kind": "autopilot"})
    assert sorted(results) == ["seed=0", "seed=1"]
    assert {m["status"] for m in results.values()} == {"ok"}
    assert {m["controller"] for m in results.values()} == {"autopilot"}
    assert (tmp_path / "out" / "results.csv").is_file()
