"""How the rendered world looks: colours, marking wear, camera jitter and image degradations.

`Appearance()` is the evaluation look (no randomisation). `random_appearance(seed)` draws a
plausible variation for training data: every random choice lives in the returned value, so
rendering stays a pure function of (snapshot, road, camera, appearance). Colours are BGR uint8
triples (OpenCV order).
"""

from __future__ import annotations

import colorsys
import zlib
from dataclasses import dataclass

import numpy as np

BGR = tuple[int, int, int]

# Common car paints (BGR): white, silver, grey, black, red, blue, dark green, yellow, orange.
DEFAULT_PALETTE: tuple[BGR, ...] = (
    (225, 225, 225),
    (180, 178, 172),
    (105, 105, 105),
    (40, 40, 44),
    (40, 40, 200),
    (160, 80, 30),
    (60, 110, 40),
    (40, 200, 230),
    (30, 120, 235),
)


HAZE_START_M = 40.0  # m, the ground and cars are untouched by haze closer than this


@dataclass(frozen=True)
class Appearance:
    sky_top_bgr: BGR = (215, 165, 110)  # zenith blue
    sky_horizon_bgr: BGR = (232, 218, 200)  # pale haze at the horizon; far ground fades to it
    grass_bgr: BGR = (60, 125, 75)  # mown verge
    shoulder_bgr: BGR = (105, 125, 135)  # gravel strip beyond the asphalt
    shoulder_m: float = 1.5  # m, its width beyond each carriageway edge (SUMO has none)
    road_bgr: BGR = (92, 92, 92)  # dry asphalt
    marking_bgr: BGR = (235, 235, 235)  # white paint
    marking_alpha: float = 1.0  # 1 = fresh paint, lower = worn (mixed into the asphalt colour)
    marking_width_m: float = 0.15  # m, typical lane line width
    dash_missing_fraction: float = 0.0  # share of dashes worn away entirely (0 = none)
    wear_seed: int = 0  # which dashes are worn away
    haze: float = 0.35  # 0..1: how far the ground at the horizon fades to sky_horizon_bgr
    haze_distance_m: float = 250.0  # m, e-folding distance of the fade
    vehicle_palette: tuple[BGR, ...] = DEFAULT_PALETTE  # agent colour = palette[crc32(id) % n]
    vehicle_colours: tuple[tuple[str, BGR], ...] = ()  # (vehicle id, colour) overrides
    vehicle_height_m: float = 1.4  # m, box height of every car (VehicleState has none); < camera
    vehicle_shading: tuple[float, float, float] = (0.78, 0.58, 1.0)  # rear/front, side, roof
    pitch_jitter_deg: float = 0.0  # deg, added to CameraConfig.pitch_deg (down positive)
    roll_jitter_deg: float = 0.0  # deg, added to CameraConfig.roll_deg
    height_jitter_m: float = 0.0  # m, added to CameraConfig.height_m
    gain: float = 1.0  # brightness: out = gain * in + bias
    bias: float = 0.0  # grey levels
    blur_sigma_px: float = 0.0  # Gaussian blur of the final image (0 = off)
    noise_sigma: float = 0.0  # grey levels, additive Gaussian noise (0 = off)
    noise_seed: int = 0  # mixed with the snapshot step, so noise is fresh each frame

    def __post_init__(self) -> None:
        if not self.vehicle_palette:
            raise ValueError("vehicle_palette must hold at least one colour")
        if not (0.0 <= self.marking_alpha <= 1.0 and 0.0 <= self.haze <= 1.0):
            raise ValueError("marking_alpha and haze must lie in [0, 1]")
        if min(self.marking_width_m, self.haze_distance_m, self.vehicle_height_m) <= 0:
            raise ValueError("marking_width_m, haze_distance_m and vehicle_height_m must be > 0")
        if self.shoulder_m < 0:
            raise ValueError("shoulder_m must be >= 0")
        if not 0.0 <= self.dash_missing_fraction <= 1.0:
            raise ValueError("dash_missing_fraction must lie in [0, 1]")

    def vehicle_colour(self, vehicle_id: str) -> BGR:
        """Stable colour of a vehicle: the override if any, else a palette entry from its id."""
        for vid, colour in self.vehicle_colours:
            if vid == vehicle_id:
                return colour
        palette = self.vehicle_palette
        return palette[zlib.crc32(vehicle_id.encode()) % len(palette)]

    @property
    def marking_colour(self) -> BGR:
        """The paint as seen: marking_bgr mixed into the asphalt by marking_alpha."""
        a = self.marking_alpha
        return tuple(
            int(round(a * m + (1 - a) * r)) for m, r in zip(self.marking_bgr, self.road_bgr)
        )  # type: ignore[return-value]

    @property
    def has_post_effects(self) -> bool:
        return (
            self.gain != 1.0 or self.bias != 0.0 or self.blur_sigma_px > 0 or self.noise_sigma > 0
        )


def _hsv(rng: np.random.Generator, h_deg, s, v) -> BGR:
    """A BGR colour with hue, saturation and value drawn uniformly from the given ranges."""
    hue = rng.uniform(*h_deg) % 360 / 360
    r, g, b = colorsys.hsv_to_rgb(hue, rng.uniform(*s), rng.uniform(*v))
    return int(round(b * 255)), int(round(g * 255)), int(round(r * 255))


def random_appearance(seed: int | np.random.Generator | None = None) -> Appearance:
    """A plausible training look: seeded, so the same seed gives the same Appearance."""
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    overcast = rng.random() < 0.3
    sky_sat = (0.0, 0.08) if overcast else (0.25, 0.6)
    sky_top = _hsv(rng, (195, 225), sky_sat, (0.55, 0.95))
    sky_horizon = _hsv(rng, (190, 230), (0.0, 0.15), (0.7, 0.98))
    palette = tuple(
        _hsv(rng, (0, 360), (0.0, 0.9), (0.15, 0.95)) for _ in range(int(rng.integers(4, 10)))
    )
    return Appearance(
        sky_top_bgr=sky_top,
        sky_horizon_bgr=sky_horizon,
        grass_bgr=_hsv(rng, (45, 125), (0.3, 0.7), (0.25, 0.6)),
        shoulder_bgr=_hsv(rng, (20, 50), (0.05, 0.4), (0.3, 0.65)),
        road_bgr=_hsv(rng, (0, 360), (0.0, 0.1), (0.22, 0.5)),
        marking_bgr=_hsv(rng, (40, 60), (0.0, 0.3), (0.75, 1.0)),
        marking_alpha=float(rng.uniform(0.55, 1.0)),
        marking_width_m=float(rng.uniform(0.10, 0.22)),
        dash_missing_fraction=float(rng.choice([0.0, rng.uniform(0.0, 0.35)])),
        wear_seed=int(rng.integers(0, 2**31)),
        haze=float(rng.uniform(0.1, 0.6)),
        haze_distance_m=float(rng.uniform(150.0, 400.0)),
        vehicle_palette=palette,
        vehicle_height_m=float(rng.uniform(1.35, 1.7)),
        vehicle_shading=(
            float(rng.uniform(0.65, 0.9)),
            float(rng.uniform(0.45, 0.7)),
            float(rng.uniform(0.9, 1.1)),
        ),
        pitch_jitter_deg=float(rng.uniform(-1.0, 1.0)),
        roll_jitter_deg=float(rng.uniform(-1.5, 1.5)),
        height_jitter_m=float(rng.uniform(-0.1, 0.1)),
        gain=float(rng.uniform(0.75, 1.25)),
        bias=float(rng.uniform(-20.0, 20.0)),
        blur_sigma_px=float(rng.choice([0.0, rng.uniform(0.3, 1.0)])),
        noise_sigma=float(rng.uniform(0.0, 6.0)),
        noise_seed=int(rng.integers(0, 2**31)),
        shoulder_m=float(rng.uniform(0.3, 3.0)),  # drawn last: a seed keeps its other draws
    )


__all__ = ["BGR", "DEFAULT_PALETTE", "Appearance", "random_appearance"]
