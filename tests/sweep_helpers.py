"""What the sweep tests share: a tiny sweep, reading its results.csv, finding processes."""

from __future__ import annotations

import csv
from pathlib import Path

from cosim.cli import main

LAPS = 0.025  # about 95 m of the test track: a second or two per point
BASE = f"""\
laps: {LAPS}
agents: {{count: 2}}
controller: {{kind: autopilot}}
output: {{plot: false}}
"""
TINY = """\
base: base.yaml
grid:
  agents.count: [2, 3]
  seed: [0, 1]
"""
NAMES = [
    "agents.count=2__seed=0",
    "agents.count=2__seed=1",
    "agents.count=3__seed=0",
    "agents.count=3__seed=1",
]


def sweep_file(folder: Path, text: str, base: str = BASE) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "base.yaml").write_text(base)
    path = folder / "sweep.yaml"
    path.write_text(text)
    return path


def rows(results: Path) -> list[dict[str, str]]:
    with open(results, newline="") as f:
        return list(csv.DictReader(f))


def deterministic(results: Path) -> list[dict[str, str]]:
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in rows(results)]


def run_reference(folder: Path) -> Path:
    """The tiny 2 x 2 sweep, run uninterrupted with local workers; its sweep folder."""
    sweep = sweep_file(folder, TINY)
    assert main(["sweep", str(sweep), "--out", str(folder / "out"), "--workers", "2"]) == 0
    return folder / "out"


def _stat(pid: str) -> list[str] | None:
    """/proc/PID/stat's fields after the command's name (state, ppid, pgrp, session, ...)."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    return text[text.rindex(")") + 2 :].split()


def session(sid: int) -> list[str]:
    """The live (not zombie) processes of session `sid`: pid and state, from /proc."""
    found = []
    for entry in Path("/proc").iterdir():
        fields = _stat(entry.name) if entry.name.isdigit() else None
        if fields and int(fields[3]) == sid and fields[0] != "Z":
            found.append(f"{entry.name} {fields[0]}")
    return found


def descendants(pid: int) -> dict[int, str]:
    """The live descendants of process `pid`: pid -> start time (to tell a reused pid)."""
    parent = {}
    for entry in Path("/proc").iterdir():
        fields = _stat(entry.name) if entry.name.isdigit() else None
        if fields and fields[0] != "Z":
            parent[int(entry.name)] = (int(fields[1]), fields[19])
    found, grown = {}, True
    while grown:
        grown = False
        for child, (ppid, start) in parent.items():
            if child not in found and (ppid == pid or ppid in found):
                found[child] = start
                grown = True
    return found


def alive(procs: dict[int, str]) -> list[int]:
    """Those of `procs` (descendants' result) still running, not zombies."""
    left = []
    for pid, start in procs.items():
        fields = _stat(str(pid))
        if fields and fields[0] != "Z" and fields[19] == start:
            left.append(pid)
    return left
