"""The ground raster: road surface, shoulders and markings drawn from the Road's lane geometry.

Everything on the ground is drawn with cv2.fillPoly into a raster that is related to the Host's
ground plane (host frame: x forward, y left, metres) by a 3x3 homography G, so straight ground
edges stay straight and the camera image is one cv2.warpPerspective of the raster away.

The camera's raster is projective, not metric: with w = x - x_cam + c (c = focus_m),

    col = a_off - S_a * y / w,      row = pad + S_b * c / w,
    S_a = lateral_scale * f,        S_b = longitudinal_scale * f * h / c

(f the camera's focal length in px, h its height), i.e. the view of a virtual, horizontally
looking pinhole camera c metres behind the real one (its height only scales rows). Its sampling
falls off with distance like the camera's own (lateral ~1/x, longitudinal ~1/x^2), so ONE
raster covers the ground from the bottom of the image to the horizon (row `pad` is x =
infinity): 170 x 582 px for 280 x 210 (1.7x the image's pixels; a metric raster as sharp at
10 m over just the 100 m ahead would need ~2 Mpx, and a coarser one blurs the near road or
aliases the far one). Against the image, the raster samples 2x/(x + c) as finely across the
road and 4x^2/(x + c)^2 as finely along it (x metres ahead of the camera): at least as fine from
6 m on, 1.6x / 2.5x coarser at the bottom row (2.8 m), where the warp's bilinear filter blurs
edges a little. The map is singular at w = 0 (c behind the camera), so ground polygons are
clipped to w >= c/4; a frame first drops the road samples that lie wholly before the nearest
visible ground, which in normal driving leaves nothing to clip. The same drawing code renders
the metric bird's-eye debug view (G affine, w = 1).

Only the Road's s-window [s - behind_m, s + ahead_m] is drawn: another part of a loop that comes
into view (across the grass) is not.

Per-Road geometry (border offsets, lane boundary offsets, dash segments) is computed once and
cached by Road identity; a frame only transforms the samples of the s-window in view.
"""

from __future__ import annotations

import functools
import math
import weakref
from dataclasses import dataclass

import cv2
import numpy as np

from cosim.appearance import Appearance
from cosim.road import Road
from cosim.state import VehicleState

SHIFT = 4  # fractional bits of the fixed-point vertices given to OpenCV (1/16 px)
SHOULDER_M = 1.5  # m, gravel strip beyond each carriageway edge
EDGE_INSET_M = 0.1  # m, gap between the carriageway edge and its solid edge line
DASH_M = 3.0  # m, painted part of a dashed lane line
DASH_PERIOD_M = 12.0  # m, dash + gap (3 m / 9 m, a common highway pattern)


@dataclass(frozen=True)
class RasterConfig:
    focus_m: float = 6.0  # m, c: the virtual pinhole this far behind the camera sets the fall-off
    lateral_scale: float = 2.0  # raster/image lateral sampling as x -> inf (2: sharp from ~6 m)
    longitudinal_scale: float = 4.0  # same, along the road (4: sharp from ~6 m, smooth at 60 deg)
    behind_m: float = 12.0  # m of road behind the Host taken into the window
    ahead_m: float = 250.0  # m of road ahead drawn (beyond it: grass up to the horizon)
    spacing_per_m: float = 0.06  # samples every max(ds, 0.06 x) m: sub-pixel chords (0 = all)
    dash_range_m: float = 160.0  # m, farther dashes are below a pixel at 280 px width
    pad_px: int = 2  # px of border around the raster

    def __post_init__(self) -> None:
        for name in ("focus_m", "lateral_scale", "longitudinal_scale", "ahead_m"):
            if getattr(self, name) <= 0:
                raise ValueError(f"raster.{name} must be > 0, got {getattr(self, name)}")
        if self.behind_m < 0 or self.spacing_per_m < 0 or self.dash_range_m < 0:
            raise ValueError("raster.behind_m, spacing_per_m and dash_range_m must be >= 0")


@dataclass(frozen=True, eq=False)
class RoadMarks:
    """Per-Road arrays the ground drawing needs, in the Road's sample indexing."""

    samples: np.ndarray  # (N, 7): x, y, 1, left normal (nx, ny), right edge d, left edge d
    dash_table: np.ndarray  # (B, periods) row into the dash arrays, -1 = no dash there
    dash_ends: np.ndarray  # (D, 2, 5): x, y, 1, nx, ny at the dash's first and last sample
    dash_centre_m: np.ndarray  # (D, 2) d of the lane boundary at both ends
    dash_u: np.ndarray  # (D,) lottery number in [0, 1) for marking wear


_MARKS: weakref.WeakKeyDictionary[Road, RoadMarks] = weakref.WeakKeyDictionary()


def road_marks(road: Road) -> RoadMarks:
    """The cached marking geometry of a Road (built once per Road object)."""
    marks = _MARKS.get(road)
    if marks is None:
        marks = _build_marks(road)
        _MARKS[road] = marks
    return marks


def _periods(road: Road) -> int:
    if road.closed:
        return max(1, int(road.length_m // DASH_PERIOD_M))
    return max(1, int((road.length_m - DASH_M) // DASH_PERIOD_M) + 1)


def _build_marks(road: Road) -> RoadMarks:
    n = len(road.xy)
    yaw = road.yaw_rad
    samples = np.column_stack([
        road.xy, np.ones(n), -np.sin(yaw), np.cos(yaw), road.right_border_m, road.left_border_m,
    ]).astype(float)
    offsets, widths = road.lane_offsets_m, road.lane_widths_m
    boundary = offsets[:, :-1] + widths[:, :-1] / 2  # between lane j and j + 1
    boundary[np.isnan(offsets[:, 1:])] = np.nan  # no lane to the left: no boundary
    periods = _periods(road)
    s0 = np.arange(periods) * DASH_PERIOD_M
    i0 = np.round(s0 / road.ds_m).astype(np.int64) % n
    i1 = np.round((s0 + DASH_M) / road.ds_m).astype(np.int64)
    i1 = i1 % n if road.closed else np.minimum(i1, n - 1)
    table = np.full((boundary.shape[1], periods), -1, np.int64)
    ends, centre = [], []
    for b in range(boundary.shape[1]):
        ok = ~np.isnan(boundary[i0, b]) & ~np.isnan(boundary[i1, b])
        table[b, ok] = np.arange(int(ok.sum())) + len(ends)
        ends.extend(np.stack([i0[ok], i1[ok]], axis=1))
        centre.extend(np.stack([boundary[i0[ok], b], boundary[i1[ok], b]], axis=1))
    ends_i = np.array(ends, np.int64).reshape(-1, 2)
    return RoadMarks(
        samples=samples,
        dash_table=table,
        dash_ends=samples[ends_i][..., :5],
        dash_centre_m=np.array(centre, float).reshape(-1, 2),
        dash_u=np.random.default_rng(20240601).random(len(ends_i)),
    )


# ---------------------------------------------------------------------- raster geometry
@dataclass(frozen=True, eq=False)
class RasterSpec:
    """Where a raster lies on the Host's ground plane."""

    G: np.ndarray  # (3, 3) host ground (x, y, 1) -> raster (col, row, 1), homogeneous
    shape: tuple[int, int]  # (rows, cols)
    w_visible: float | None  # smallest w of the ground the camera sees (None: metric raster)
    w_clip: float | None  # polygons are clipped to w >= w_clip (None: no clipping)


def perspective_raster(
    H_ground: np.ndarray, image_size: tuple[int, int], focal_px: float, cam_x_m: float,
    cam_height_m: float, cfg: RasterConfig,
) -> RasterSpec:
    """The projective raster covering all ground a camera with ground->image homography
    H_ground sees (image_size = (width, height))."""
    width, height = image_size
    c = cfg.focus_m
    # Ground points under the image border (rows below the horizon only): they bound the view.
    u = np.linspace(-0.5, width - 0.5, width + 1)  # pixel-area edges, not centres
    v = np.linspace(-0.5, height - 0.5, 4 * height)
    border = np.concatenate([
        np.stack([u, np.full_like(u, height - 0.5)], 1),
        np.stack([np.full_like(v, -0.5), v], 1),
        np.stack([np.full_like(v, width - 0.5), v], 1),
        np.stack([u, np.full_like(u, -0.5)], 1),
    ])
    ground = np.column_stack([border, np.ones(len(border))]) @ np.linalg.inv(H_ground).T
    front = ground[:, 2] > 1e-9
    if not front.any():
        raise ValueError("the camera sees no ground (pitched above the horizon)")
    gx, gy = ground[front, 0] / ground[front, 2], ground[front, 1] / ground[front, 2]
    w = gx - cam_x_m + c
    s_a = cfg.lateral_scale * focal_px
    s_b = cfg.longitudinal_scale * focal_px * cam_height_m / c
    a_max = 1.03 * float(np.max(np.abs(s_a * gy / w))) + 1.0
    w_vis = float(w.min())
    cols = 2 * (int(math.ceil(a_max)) + cfg.pad_px)
    rows = int(math.ceil(s_b * c / w_vis)) + 2 * cfg.pad_px
    a_off, pad, k = cols / 2, float(cfg.pad_px), c - cam_x_m
    G = np.array([[a_off, -s_a, a_off * k], [pad, 0.0, pad * k + s_b * c], [1.0, 0.0, k]])
    return RasterSpec(G=G, shape=(rows, cols), w_visible=w_vis, w_clip=0.25 * c)


def metric_raster(size_px: tuple[int, int], metres_per_px: float, host_row_frac: float):
    """A host-aligned top view (width, height): forward is up, the Host's centre at
    (width / 2, host_row_frac * height)."""
    width, height = size_px
    k = 1.0 / metres_per_px
    G = np.array([[0.0, -k, width / 2], [-k, 0.0, host_row_frac * height], [0.0, 0.0, 1.0]])
    return RasterSpec(G=G, shape=(height, width), w_visible=None, w_clip=None)


def host_to_raster(spec: RasterSpec, host: VehicleState) -> np.ndarray:
    """Q: network (x, y, 1) -> raster homogeneous, for this Host pose."""
    c, s = math.cos(host.yaw_rad), math.sin(host.yaw_rad)
    world_to_host = np.array([
        [c, s, -(c * host.x_m + s * host.y_m)],
        [-s, c, s * host.x_m - c * host.y_m],
        [0.0, 0.0, 1.0],
    ])
    return spec.G @ world_to_host


# ---------------------------------------------------------------------- drawing
@functools.lru_cache(maxsize=32)
def _window_offsets(n: int, ds_m: float, closed: bool, cfg: RasterConfig) -> np.ndarray:
    """Sample offsets from the Host's sample: every sample near it, sparser far ahead (the
    far road covers few pixels)."""
    ahead, x = [], 0.0
    while x <= cfg.ahead_m:
        ahead.append(int(round(x / ds_m)))
        x += max(ds_m, cfg.spacing_per_m * x)
    rel = np.concatenate([np.arange(-int(cfg.behind_m / ds_m), 0), np.unique(ahead)])
    return rel[rel - rel[0] < n - 1] if closed else rel


def _clip(poly: np.ndarray, w_clip: float) -> np.ndarray:
    """Sutherland-Hodgman clip of one homogeneous polygon (V, 3) to w >= w_clip (the map from
    ground to homogeneous raster coordinates is linear, so clipping there is exact)."""
    inside = poly[:, 2] >= w_clip
    if inside.all():
        return poly
    nxt = np.roll(poly, -1, axis=0)
    cross = inside != np.roll(inside, -1)
    dw = nxt[:, 2] - poly[:, 2]
    t = np.where(cross, (w_clip - poly[:, 2]) / np.where(cross, dw, 1.0), 0.0)
    cut = poly + t[:, None] * (nxt - poly)
    out = np.stack([poly, cut], axis=1).reshape(-1, 3)
    return out[np.stack([inside, cross], axis=1).reshape(-1)]


def _fixed(h: np.ndarray) -> np.ndarray:
    """Homogeneous raster points (..., 3) -> fixed-point int32 pixels (..., 2)."""
    return np.rint(h[..., :2] * ((1 << SHIFT) / h[..., 2:3])).astype(np.int32)


_TO_RIGHT = np.array([1.0, 1, 1, 1, 0, 0, 0, 0])  # which of the 8 lines hang on the right edge
_PAINT = np.array([0.0, 0, 0, 1, -1, 0, 0, 0])  # the inner sides of the two edge lines


def draw_ground(
    raster: np.ndarray, road: Road, host: VehicleState, spec: RasterSpec, look: Appearance,
    cfg: RasterConfig,
) -> None:
    """Draw shoulders, asphalt, edge lines and dashed lane lines into `raster` (already filled
    with grass), in place."""
    marks = road_marks(road)
    Q = host_to_raster(spec, host)
    # One matrix takes (x, y, 1, nx, ny) to the raster point A of the centreline and B = dA/dd.
    lift = np.zeros((5, 6))
    lift[:3, :3], lift[3:, 3:] = Q.T, Q[:, :2].T
    n = len(marks.samples)
    rel = _window_offsets(n, road.ds_m, road.closed, cfg)
    s_host = host.s_m
    if not math.isfinite(s_host):  # not placed on the Road by the bridge: project (slow, rare)
        s_host = float(road.project(host.x_m, host.y_m)[0][0])
    i_host = int(s_host / road.ds_m)
    if road.closed:
        idx = (i_host + rel) % n
    else:
        idx = i_host + rel
        rel = rel[(idx >= 0) & (idx < n)]
        idx = i_host + rel
    if len(idx) < 2:
        return
    smp = marks.samples[idx]
    ab = smp[:, :5] @ lift  # (K, 6)
    # Lines, right to left: shoulder, edge, edge line (outer, inner) | the same on the left.
    # Painted lines are kept >= 1 raster px wide so that far ones do not break up.
    px_m = 1.0 / abs(spec.G[0, 1])  # metres per raster px at w = 1 (w scales it)
    paint = np.maximum(look.marking_width_m, ab[:, 2] * px_m)
    e = EDGE_INSET_M
    const = np.array([-SHOULDER_M, 0.0, e, e, -e, -e, 0.0, SHOULDER_M])
    d = smp[:, 5:6] * _TO_RIGHT + smp[:, 6:7] * (1.0 - _TO_RIGHT) + const + paint[:, None] * _PAINT
    P = ab[:, None, :3] + d[:, :, None] * ab[:, None, 3:]  # (K, 8, 3)

    start, clip = 0, False
    if spec.w_visible is not None and spec.w_clip is not None:
        # Drop the leading samples that lie wholly before the nearest visible ground (w below
        # w_visible is never seen): usually that removes everything behind the clip line, so
        # the strips need no clipping.
        host_j = int(np.searchsorted(rel, 0))
        seen = P[: host_j + 8, ::7, 2].max(axis=1) > spec.w_visible
        start = max(int(np.argmax(seen)) - 1, 0) if seen.any() else max(len(seen) - 1, 0)
        clip = bool(P[start:, ::7, 2].min() < spec.w_clip)
    P = P[start:]
    if clip:
        def strip(a: int, b: int) -> np.ndarray:
            return _fixed(_clip(np.concatenate([P[:, a], P[::-1, b]]), spec.w_clip))
    else:
        F = _fixed(P)

        def strip(a: int, b: int) -> np.ndarray:
            return np.concatenate([F[:, a], F[::-1, b]])

    lines = [strip(2, 3), strip(4, 5)]
    lines.extend(_dashes(marks, road, s_host, lift, look, cfg, spec.w_clip, px_m))
    for polys, colour in (([strip(0, 7)], look.shoulder_bgr), ([strip(1, 6)], look.road_bgr),
                          (lines, look.marking_colour)):
        polys = [p for p in polys if len(p) >= 3]  # clipping can leave nothing
        if polys:
            cv2.fillPoly(raster, polys, colour, cv2.LINE_8, SHIFT)


def _dashes(marks: RoadMarks, road: Road, s_m: float, lift: np.ndarray, look: Appearance,
            cfg: RasterConfig, w_clip: float | None, px_m: float) -> np.ndarray:
    """Fixed-point quads (M, 4, 2) of the dashes in the window that the wear left."""
    table = marks.dash_table
    if len(marks.dash_u) == 0:
        return table[:0, :0].reshape(0, 4, 2).astype(np.int32)
    periods = table.shape[1]
    k = np.arange(
        math.ceil((s_m - cfg.behind_m) / DASH_PERIOD_M),
        math.floor((s_m + min(cfg.dash_range_m, cfg.ahead_m)) / DASH_PERIOD_M) + 1,
    )
    k = k % periods if road.closed else k[(k >= 0) & (k < periods)]
    rows = table[:, k].ravel()
    rows = rows[rows >= 0]
    if look.dash_missing_fraction > 0:
        phase = (look.wear_seed * 0.6180339887498949) % 1.0
        rows = rows[(marks.dash_u[rows] + phase) % 1.0 >= look.dash_missing_fraction]
    ab = marks.dash_ends[rows] @ lift  # (M, 2, 6)
    half = np.maximum(look.marking_width_m, ab[..., 2:3] * px_m) / 2  # >= 1 raster px wide
    centre = marks.dash_centre_m[rows][..., None]
    lo = ab[..., :3] + (centre - half) * ab[..., 3:]
    hi = ab[..., :3] + (centre + half) * ab[..., 3:]
    quads = np.concatenate([lo, hi[:, ::-1]], axis=1)  # (M, 4, 3)
    if w_clip is not None:
        quads = quads[quads[:, :, 2].min(axis=1) >= w_clip]
    return _fixed(quads)


__all__ = [
    "RasterConfig", "RasterSpec", "RoadMarks", "draw_ground", "host_to_raster",
    "metric_raster", "perspective_raster", "road_marks",
]
