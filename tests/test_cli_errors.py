"""Bad input: one clear line on stderr, exit code 2, no traceback, nothing written."""

from __future__ import annotations

import subprocess

import pytest
import sumolib

from cosim.cli import main


@pytest.fixture(scope="module")
def straight_net(tmp_path_factory) -> str:
    """A 1 km straight two-edge road: a network with no loop."""
    d = tmp_path_factory.mktemp("straight")
    (d / "n.nod.xml").write_text(
        '<nodes><node id="a" x="0" y="0"/><node id="b" x="500" y="0"/>'
        '<node id="c" x="1000" y="0"/></nodes>'
    )
    (d / "n.edg.xml").write_text(
        '<edges><edge id="ab" from="a" to="b" numLanes="2"/>'
        '<edge id="bc" from="b" to="c" numLanes="2"/></edges>'
    )
    out = d / "straight.net.xml"
    subprocess.run(
        [sumolib.checkBinary("netconvert"), "-n", str(d / "n.nod.xml"), "-e", str(d / "n.edg.xml"),
         "-o", str(out)], check=True, capture_output=True,
    )  # fmt: skip
    return str(out)


def _run(tmp_path, capsys, *args: str) -> tuple[int, str]:
    cfg = tmp_path / "exp.yaml"
    cfg.write_text("laps: 0.01\nagents: {count: 2}\n")
    code = main(["run", str(cfg), "--out", str(tmp_path / "out"), *args])
    err = capsys.readouterr().err
    return code, err


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--set", "agents.cout=3"], "agents.cout: unknown key"),
        (["--set", "agents.count=many"], "agents.count: expected int"),
        (["--set", "agents.count=-1"], "agents.count: expected a value >= 0"),
        (["--set", "controller.kind=magic"], "controller.kind: expected one of"),
        (["--set", "network=sumo_nets/nope.net.xml"], "network:"),
        (["--set", "route=[e0, e0]"], "does not connect"),
        (["--set", "agents.count=5000"], "do not fit on this road"),
        (["--set", "agents.profiles={fast: {maxSpeeed: 30}}"], "unknown SUMO vType attribute"),
        (["--set", "agents.behaviours={warp: 1.0}"], "no such profile"),
        # Non-finite numbers never pass a range check (issue 17, defect 4).
        (["--set", "laps=.nan"], "laps: expected a finite number, got nan"),
        (["--set", "duration_s=.inf"], "duration_s: expected a finite number, got inf"),
        (["--set", "host.car.mass_kg=.nan"], "host.car.mass_kg: expected a finite number"),
        (["--set", "perception.rate_hz=.nan"], "perception.rate_hz: expected a finite number"),
        (["--set", "host.max_speed_kmh=.nan"], "host.max_speed_kmh: expected a finite number"),
        # Impossible car parameters (defect 5) and a perception rate above the steps' (13).
        (["--set", "host.car.mass_kg=-1400"], "host.car.mass_kg: expected a value >= 100"),
        (["--set", "host.car.wheelbase_m=1"], "host.car.cog_to_front_axle_m: 1.22 m is not"),
        (["--set", "perception.rate_hz=1000"], "perception.rate_hz: 1000 Hz is faster than"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, args, message) -> None:
    code, err = _run(tmp_path, capsys, *args)
    assert code == 2
    assert message in err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_not_a_sumo_network(tmp_path, capsys) -> None:
    bogus = tmp_path / "bogus.net.xml"
    bogus.write_text("this is not xml")
    code, err = _run(tmp_path, capsys, "--set", f"network={bogus}")
    assert code == 2 and "not a readable SUMO network" in err


def test_network_without_a_loop(tmp_path, capsys, straight_net) -> None:
    code, err = _run(tmp_path, capsys, "--set", f"network={straight_net}")
    assert code == 2 and "no closed loop" in err


def test_corrupt_checkpoint(tmp_path, capsys) -> None:
    bad = tmp_path / "model.pt"
    bad.write_bytes(b"not a checkpoint at all")
    code, err = _run(
        tmp_path, capsys, "--set", "perception.kind=cnn", "--set", f"perception.checkpoint={bad}"
    )
    assert code == 2 and err.startswith("error: perception.checkpoint:")
    assert len(err.strip().splitlines()) == 1


def test_missing_checkpoint(tmp_path, capsys) -> None:
    code, err = _run(tmp_path, capsys, "--set", "perception.kind=cnn")
    assert code == 2 and "perception.checkpoint: required" in err


def test_missing_experiment_file(tmp_path, capsys) -> None:
    code = main(["run", str(tmp_path / "missing.yaml")])
    assert code == 2 and "no such file" in capsys.readouterr().err
