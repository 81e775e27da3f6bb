"""The Agents: behaviour profiles (SUMO vTypes), the mix, and where each Agent starts.

A profile is any set of SUMO vType attributes (checked against SUMO's own XML schema, so a
typo is an error before SUMO starts); `cosim/sim/behaviours.yaml` holds the shipped ones. The
mix gives each profile's share of the Agents. Agents are spread evenly along the route over all
lanes with at least `min_gap_m` bumper to bumper in a lane, and kept clear of the Host's start.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np
import yaml

from cosim.road.road import Road

BEHAVIOURS_FILE = Path(__file__).parent / "behaviours.yaml"
DEFAULT_LENGTH_M = 4.5  # an Agent's length unless its profile sets one (a mid-size saloon)
DEFAULT_WIDTH_M = 1.8  # likewise its width


class TrafficError(ValueError):
    """Agents that cannot be set up as asked; str() is one line naming the key at fault."""


@lru_cache(maxsize=1)
def vtype_attributes() -> frozenset[str]:
    """Attribute names SUMO's schema allows on <vType> (from SUMO_HOME/data/xsd)."""
    import sumo

    xsd = Path(sumo.SUMO_HOME) / "data" / "xsd" / "types" / "route.xsd"
    ns = "{http://www.w3.org/2001/XMLSchema}"
    root = ET.parse(xsd).getroot()
    names = set()
    for complex_type in root.iter(f"{ns}complexType"):
        if complex_type.get("name") in ("vTypeBaseType", "vTypeType"):
            names.update(a.get("name") for a in complex_type.iter(f"{ns}attribute"))
    return frozenset(n for n in names if n)


def load_profiles(extra: dict[str, dict[str, object]] | None = None) -> dict[str, dict[str, str]]:
    """The shipped profiles, with `extra` added or replacing same-named ones; all validated."""
    profiles = yaml.safe_load(BEHAVIOURS_FILE.read_text())
    profiles.update(extra or {})
    allowed = vtype_attributes()
    out: dict[str, dict[str, str]] = {}
    for name, attrs in profiles.items():
        if not isinstance(attrs, dict):
            raise TrafficError(f"agents.profiles.{name}: expected a mapping of vType attributes")
        for key in attrs:
            if key not in allowed or key == "id":
                raise TrafficError(f"agents.profiles.{name}.{key}: unknown SUMO vType attribute")
        out[name] = {k: _xml_value(v) for k, v in attrs.items()}
    return out


def _xml_value(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def assign_profiles(count: int, mix: dict[str, float], profiles: dict, seed: int) -> list[str]:
    """`count` profile names in the shares of `mix` (largest remainder), shuffled by seed."""
    for name, share in mix.items():
        if name not in profiles:
            known = ", ".join(sorted(profiles))
            raise TrafficError(f"agents.behaviours.{name}: no such profile (known: {known})")
        if share < 0:
            raise TrafficError(f"agents.behaviours.{name}: share must be >= 0, got {share}")
    total = sum(mix.values())
    if count and total <= 0:
        raise TrafficError("agents.behaviours: the shares sum to zero")
    exact = {n: count * s / total for n, s in mix.items()} if count else {}
    counts = {n: int(math.floor(v)) for n, v in exact.items()}
    spare = count - sum(counts.values())
    for n in sorted(exact, key=lambda n: (counts[n] - exact[n], n))[:spare]:
        counts[n] += 1
    names = [n for n in mix for _ in range(counts.get(n, 0))]
    np.random.default_rng(seed).shuffle(names)
    return names


def vehicle_size(profile: dict[str, str]) -> tuple[float, float]:
    return float(profile.get("length", DEFAULT_LENGTH_M)), float(
        profile.get("width", DEFAULT_WIDTH_M)
    )


@dataclass(frozen=True)
class AgentPlacement:
    id: str
    profile: str
    s_m: float  # centre of the car along the road
    lane_index: int  # SUMO's, 0 = rightmost


def place_agents(
    road: Road,
    profile_names: list[str],
    profiles: dict[str, dict[str, str]],
    *,
    host_s_m: float,
    min_gap_m: float,
    clear_behind_m: float,
    clear_ahead_m: float,
    seed: int,
) -> list[AgentPlacement]:
    """Spread the Agents evenly over the route's lanes, away from the Host's start.

    Slots are laid out in every lane at a pitch of (longest car + min_gap_m); the Agents take
    evenly spaced slots of the s-sorted list, so any count up to the number of slots fits.
    """
    count = len(profile_names)
    if count == 0:
        return []
    pitch = max(vehicle_size(profiles[p])[0] for p in set(profile_names)) + min_gap_m
    rng = np.random.default_rng(seed)
    phase = rng.uniform(0.0, pitch)
    rows: list[tuple[float, int]] = []  # (s, lane count) of each row of slots across the road
    for along in np.arange(phase, road.length_m, pitch):
        if road.closed:
            s = float(road.wrap(host_s_m + clear_ahead_m + along))
            if -clear_behind_m < float(road.ds_between(host_s_m, s)) < clear_ahead_m:
                continue
        else:
            s = float(along)
            if host_s_m - clear_behind_m < s < host_s_m + clear_ahead_m:
                continue
        rows.append((s, int(road.lane_count[int(road.index(s))])))
    room = sum(lanes for _, lanes in rows)
    if count > room:
        raise TrafficError(
            f"agents.count: {count} Agents do not fit on this road with agents.min_gap_m="
            f"{min_gap_m:g} (room for {room})"
        )
    lane_offset = int(rng.integers(0, 4))
    if count <= len(rows):
        # Room to spare: one Agent per chosen row, rotating through the lanes.
        picks = [
            (rows[r][0], (i + lane_offset) % rows[r][1])
            for i, r in enumerate(np.floor(np.arange(count) * len(rows) / count).astype(int))
        ]
    else:
        flat = [(s, lane) for s, lanes in rows for lane in range(lanes)]
        picks = [flat[k] for k in np.floor(np.arange(count) * len(flat) / count).astype(int)]
    return [
        AgentPlacement(f"agent{i}", profile_names[i], s, lane) for i, (s, lane) in enumerate(picks)
    ]


def vtypes_xml(profiles: dict[str, dict[str, str]], host_attrs: dict[str, str]) -> str:
    """An additional-file document defining one vType per profile plus the Host's."""
    lines = ["<additional>"]
    for name, attrs in {**profiles, "host": host_attrs}.items():
        merged = {"length": str(DEFAULT_LENGTH_M), "width": str(DEFAULT_WIDTH_M), **attrs}
        text = " ".join(f"{k}={quoteattr(v)}" for k, v in merged.items())
        lines.append(f"    <vType id={quoteattr(name)} {text}/>")
    lines.append("</additional>")
    return "\n".join(lines) + "\n"
