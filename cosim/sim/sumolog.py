"""SUMO's warnings of a run (its --error-log, the run folder's sumo.log), counted by kind.

Kinds, from the lines SUMO 1.28 writes there:
- host_teleport_jump: "Vehicle 'host' moved by TraCI from A to B (dist D) with implied speed
  of V (exceeding maximum speed M)": SUMO measured the Host's move along its route as a jump;
- host_emergency_stop: "Vehicle 'host' performs emergency stop at the end of lane L because
  there is no connection to the next edge": SUMO stopped the Host at a lane's end;
- host_emergency_braking: "Vehicle 'host' performs emergency braking on lane L with decel=...":
  the Host slowed more than its vType's emergencyDecel;
- host_other: any other line about the Host, collisions aside;
  the four are the Host's consistency warnings, summed as `host`: a run whose SUMO Host is
  where the Host is has none;
- collision: "Vehicle 'a'; collision with vehicle 'b', lane=..." (collision.action warn), any
  pair, the Host's included: contacts, not inconsistencies (collisions.csv has them all);
- agent_emergency_braking, agent_emergency_stop, agent_other: the same about an Agent;
- other: anything else (network or start-up warnings, errors).
"""

from __future__ import annotations

import re
from pathlib import Path

HOST_KINDS = ("host_teleport_jump", "host_emergency_stop", "host_emergency_braking", "host_other")
KINDS = (
    *HOST_KINDS,
    "collision",
    "agent_emergency_braking",
    "agent_emergency_stop",
    "agent_other",
    "other",
)
_COLLISION = re.compile(r"collision with vehicle '")
_VEHICLE = re.compile(r"\bVehicle '([^']*)'")
_EVENTS = (
    ("moved by TraCI", "teleport_jump"),
    ("performs emergency stop", "emergency_stop"),
    ("performs emergency braking", "emergency_braking"),
)


def warning_kind(line: str, host_id: str = "host") -> str:
    """The kind (one of KINDS) of one line of SUMO's log."""
    if _COLLISION.search(line):
        return "collision"
    vehicle = _VEHICLE.search(line)
    if vehicle is None:
        return "other"
    who = "host" if vehicle.group(1) == host_id else "agent"
    event = next((name for text, name in _EVENTS if text in line), "other")
    kind = f"{who}_{event}"
    return kind if kind in KINDS else f"{who}_other"


def count_warnings(log_path: str | Path | None, host_id: str = "host") -> dict:
    """{"host": the Host's consistency warnings, "by_kind": {kind: lines}} of a SUMO log; all
    zero when there is no log."""
    counts = dict.fromkeys(KINDS, 0)
    path = Path(log_path) if log_path is not None else None
    if path is not None and path.is_file():
        for line in path.read_text(errors="replace").splitlines():
            if line.strip():
                counts[warning_kind(line, host_id)] += 1
    return {"host": sum(counts[k] for k in HOST_KINDS), "by_kind": counts}
