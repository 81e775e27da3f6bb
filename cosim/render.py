"""The Host's front camera: a pure function (Snapshot, Road, CameraConfig, Appearance) -> BGR image.

Frames. Host frame: x forward, y left, z up, origin on the ground under the car's centre. Camera
frame (OpenCV): x right, y down, z along the optical axis; the camera sits at (mount_x_m,
mount_y_m, height_m) in the host frame, pitched down by pitch_deg and rolled by roll_deg (positive
= right side down). A host-frame point p projects to pixel (u, v) by

    [X, Y, Z] = R (p - t),   u = f X / Z + (W - 1) / 2,   v = f Y / Z + (H - 1) / 2,
    f = (W / 2) / tan(hfov / 2)   (square pixels; (0, 0) is the centre of the top-left pixel).

The ground plane z = 0 maps to the image by the homography K [r1 r2 -R t]. A frame is: sky
gradient, then the ground raster (cosim.birdseye) warped in under the horizon, then the
vehicles as shaded boxes, far to near, then the appearance's image effects.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import cv2
import numpy as np

from cosim.appearance import Appearance
from cosim.birdseye import (
    SHIFT,
    RasterConfig,
    RasterSpec,
    draw_ground,
    perspective_raster,
    world_to_host,
)
from cosim.road import Road
from cosim.state import Snapshot

DEFAULT_APPEARANCE = Appearance()
_HAZE_START_M = 40.0  # m, the ground and cars are untouched by haze closer than this


@dataclass(frozen=True)
class CameraConfig:
    width_px: int = 280  # px, the paper's TORCS frame (280x210)
    height_px: int = 210  # px
    hfov_deg: float = 60.0  # deg, horizontal field of view
    height_m: float = 1.5  # m above the ground: a roof camera
    pitch_deg: float = 5.0  # deg down: horizon at ~40 % of the height, more road in view
    roll_deg: float = 0.0  # deg, positive = right side down
    mount_x_m: float = 0.5  # m ahead of the car's centre (front of the roof)
    mount_y_m: float = 0.0  # m left of the centreline
    near_m: float = 0.3  # m, near clipping plane for the vehicle boxes
    vehicle_range_m: float = 250.0  # m, farther cars are culled (a 2 m car is < 2 px there)
    raster: RasterConfig = field(default_factory=RasterConfig)  # ground raster quality

    def __post_init__(self) -> None:
        if self.width_px < 8 or self.height_px < 8:
            raise ValueError(f"camera image too small: {self.width_px}x{self.height_px}")
        if not 1.0 <= self.hfov_deg <= 170.0:
            raise ValueError(f"hfov_deg must lie in [1, 170], got {self.hfov_deg}")
        if self.height_m <= 0:
            raise ValueError(f"height_m must be > 0, got {self.height_m}")

    @property
    def focal_px(self) -> float:
        return self.width_px / 2 / math.tan(math.radians(self.hfov_deg) / 2)


@dataclass(frozen=True, eq=False)
class CameraModel:
    K: np.ndarray  # (3, 3) intrinsics
    R: np.ndarray  # (3, 3) host frame -> camera frame rotation
    t: np.ndarray  # (3,) camera centre in the host frame, metres
    H_ground: np.ndarray  # (3, 3) host ground (x, y, 1) -> image (u, v, 1)
    horizon: np.ndarray  # (3,) image line l with l . (u, v, 1) > 0 on the ground side


def camera_model(
    camera: CameraConfig, pitch_jitter_deg: float = 0.0, roll_jitter_deg: float = 0.0,
    height_jitter_m: float = 0.0,
) -> CameraModel:
    """Intrinsics, extrinsics and ground homography of the (jittered) camera."""
    f = camera.focal_px
    K = np.array([[f, 0, (camera.width_px - 1) / 2], [0, f, (camera.height_px - 1) / 2], [0, 0, 1]])
    th = math.radians(camera.pitch_deg + pitch_jitter_deg)
    ro = math.radians(camera.roll_deg + roll_jitter_deg)
    fwd = np.array([math.cos(th), 0.0, -math.sin(th)])
    right = np.array([0.0, -1.0, 0.0])
    down = np.cross(fwd, right)
    cr, sr = math.cos(ro), math.sin(ro)
    right, down = right * cr + down * sr, down * cr - right * sr
    R = np.stack([right, down, fwd])
    t = np.array([camera.mount_x_m, camera.mount_y_m, camera.height_m + height_jitter_m])
    H = K @ np.column_stack([R[:, 0], R[:, 1], -R @ t])
    line = np.linalg.inv(H).T @ np.array([0.0, 0.0, 1.0])
    bottom = np.array([(camera.width_px - 1) / 2, camera.height_px - 1.0, 1.0])
    if line @ bottom < 0:
        line = -line
    return CameraModel(K=K, R=R, t=t, H_ground=H, horizon=line)


@dataclass(frozen=True, eq=False)
class _Plan:
    """Everything about a frame that depends on the camera pose and size only."""

    model: CameraModel
    spec: RasterSpec
    warp: np.ndarray  # (3, 3) raster -> image rows [row0, H)
    row0: int  # first image row the ground can reach
    sky_band: slice  # rows crossed by the (tilted) horizon: [row0, row1)
    sky_mask: np.ndarray  # (rows of sky_band, W, 1) True above the horizon
    far_dist_m: np.ndarray  # (rows, W) ground distance, rows from row0 on beyond haze start


@functools.lru_cache(maxsize=16)
def _plan(camera: CameraConfig, pitch_j: float, roll_j: float, height_j: float) -> _Plan:
    model = camera_model(camera, pitch_j, roll_j, height_j)
    w_px, h_px = camera.width_px, camera.height_px
    spec = perspective_raster(
        model.H_ground, (w_px, h_px), camera.focal_px, float(model.t[0]), float(model.t[2]),
        camera.raster,
    )
    l0, l1, l2 = model.horizon
    rows_at_edges = [-(l0 * u + l2) / l1 for u in (-0.5, w_px - 0.5)] if abs(l1) > 1e-12 else [0]
    row0 = int(np.clip(math.floor(min(rows_at_edges)), 0, h_px))
    row1 = int(np.clip(math.ceil(max(rows_at_edges)) + 1, row0, h_px))
    vv, uu = np.mgrid[row0:row1, 0:w_px]
    sky_mask = (l0 * uu + l1 * vv + l2 <= 0)[..., None]
    shift = np.array([[1.0, 0, 0], [0, 1.0, -row0], [0, 0, 1.0]])
    warp = shift @ model.H_ground @ np.linalg.inv(spec.G)
    # Haze needs distances only where the ground is far: find those rows on the image edges
    # and centre (the nearest ground of a row lies on one of them), then map just those rows.
    edges = _ground_dist(model, np.arange(row0, h_px), np.array([0.0, (w_px - 1) / 2, w_px - 1]))
    far_rows = int(np.count_nonzero(edges.max(axis=1) > _HAZE_START_M))
    far = _ground_dist(model, np.arange(row0, row0 + far_rows), np.arange(w_px, dtype=float))
    return _Plan(model, spec, warp, row0, slice(row0, row1), sky_mask, far)


def _ground_dist(model: CameraModel, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """Camera-to-ground distance (len(rows), len(cols)) of pixels; inf above the horizon."""
    hi = np.linalg.inv(model.H_ground)
    u, v = cols[None, :], rows.astype(float)[:, None]
    gx, gy, gw = (hi[k, 0] * u + hi[k, 1] * v + hi[k, 2] for k in range(3))
    with np.errstate(divide="ignore", invalid="ignore"):
        dist = np.hypot(np.hypot(gx / gw - model.t[0], gy / gw - model.t[1]), model.t[2])
    return np.where(gw > 0, dist, np.inf)


@dataclass(frozen=True, eq=False)
class _Look:
    sky: np.ndarray  # (row1, W, 3) sky gradient (what shows above the horizon)
    grass: np.ndarray  # (rows, cols, 3) empty raster
    haze_rows: slice  # image rows where the ground is hazed
    haze_img: np.ndarray  # (rows, W, 3) the horizon colour
    haze_w: np.ndarray  # (rows, W) float32 weight of the horizon colour
    keep_w: np.ndarray  # 1 - haze_w


@functools.lru_cache(maxsize=16)
def _look(plan: _Plan, app: Appearance, width: int, height: int) -> _Look:
    l0, l1, l2 = plan.model.horizon
    v_h = -(l0 * (width - 1) / 2 + l2) / l1 if abs(l1) > 1e-12 else 0.0
    rows = plan.sky_band.stop if plan.row0 < height else height
    v = np.arange(rows, dtype=float)
    t = np.clip((v_h - v) / max(0.6 * height, 1.0), 0.0, 1.0) ** 0.8
    top, hor = np.array(app.sky_top_bgr, float), np.array(app.sky_horizon_bgr, float)
    col = np.rint(hor[None] * (1 - t[:, None]) + top[None] * t[:, None]).astype(np.uint8)
    sky = cv2.resize(col[:, None, :], (width, rows), interpolation=cv2.INTER_NEAREST)
    sky = sky.reshape(rows, width, 3)  # (resize drops a unit height axis)
    grass = np.empty((*plan.spec.shape, 3), np.uint8)
    cv2.rectangle(grass, (0, 0), (grass.shape[1], grass.shape[0]), app.grass_bgr, -1)
    alpha = _haze_alpha(plan.far_dist_m, app).astype(np.float32)
    n = int(np.count_nonzero(alpha.max(axis=1, initial=0.0) > 0.004))  # far rows come first
    haze_w = np.ascontiguousarray(alpha[:n])
    haze_img = np.empty((n, width, 3), np.uint8)
    if n:
        cv2.rectangle(haze_img, (0, 0), (width, n), app.sky_horizon_bgr, -1)
    return _Look(sky, grass, slice(plan.row0, plan.row0 + n), haze_img, haze_w,
                 np.ascontiguousarray(1.0 - haze_w))


def _haze_alpha(dist_m: np.ndarray, app: Appearance) -> np.ndarray:
    """Share of the horizon colour in what lies dist_m from the camera."""
    far = np.maximum(np.minimum(dist_m, 1e9) - _HAZE_START_M, 0.0)
    return app.haze * -np.expm1(-far / app.haze_distance_m)


def render(
    snapshot: Snapshot, road: Road, camera: CameraConfig, appearance: Appearance | None = None
) -> np.ndarray:
    """The Host camera's image of the scene: uint8 (height_px, width_px, 3), BGR."""
    host = snapshot.host
    if host is None:
        raise ValueError("render needs a snapshot with a Host")
    app = DEFAULT_APPEARANCE if appearance is None else appearance
    w_px, h_px = camera.width_px, camera.height_px
    plan = _plan(camera, app.pitch_jitter_deg, app.roll_jitter_deg, app.height_jitter_m)
    look = _look(plan, app, w_px, h_px)
    img = np.empty((h_px, w_px, 3), np.uint8)
    img[: len(look.sky)] = look.sky
    raster = look.grass.copy()
    draw_ground(raster, road, host, plan.spec, app, camera.raster)
    if plan.row0 < h_px:
        cv2.warpPerspective(
            raster, plan.warp, (w_px, h_px - plan.row0), dst=img[plan.row0 :],
            flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE,
        )
        if len(look.haze_w):
            far = img[look.haze_rows]
            cv2.blendLinear(far, look.haze_img, look.keep_w, look.haze_w, dst=far)
        band = plan.sky_band
        np.copyto(img[band], look.sky[band], where=plan.sky_mask)
    if snapshot.agents:
        _draw_vehicles(img, snapshot, plan.model, camera, app)
    if app.has_post_effects:
        img = _post(img, app, snapshot.step)
    return img


def _post(img: np.ndarray, app: Appearance, step: int) -> np.ndarray:
    """Brightness, blur and sensor noise; the noise is a crop of a fixed Gaussian tile at an
    offset hashed from (noise_seed, step), so it is deterministic and fresh each frame."""
    if app.gain != 1.0 or app.bias != 0.0:
        cv2.LUT(img, _gain_table(app.gain, app.bias), dst=img)
    if app.blur_sigma_px > 0:
        k = 2 * math.ceil(2 * app.blur_sigma_px) + 1
        img = cv2.GaussianBlur(img, (k, k), app.blur_sigma_px)
    if app.noise_sigma > 0:
        h, w = img.shape[:2]
        tile = _noise_tile(h, w)
        dy, dx = _noise_offset(app.noise_seed, step, h, w)
        crop = tile[dy : dy + h, dx : dx + w]
        img = cv2.addWeighted(img, 1.0, crop, app.noise_sigma / _NOISE_UNIT, 0.0, dtype=cv2.CV_8U)
    return img


@functools.lru_cache(maxsize=16)
def _gain_table(gain: float, bias: float) -> np.ndarray:
    """The 256-entry uint8 look-up table of v -> gain * v + bias, rounded and clipped."""
    return np.clip(np.rint(np.arange(256) * gain + bias), 0, 255).astype(np.uint8)


_MASK64 = (1 << 64) - 1


def _noise_offset(seed: int, step: int, height: int, width: int) -> tuple[int, int]:
    """(row, col) in [0, height) x [0, width): SplitMix64's finaliser of (seed, step), in plain
    Python (a numpy Generator per frame cost 10-60 µs, most of the noise's time)."""
    z = (seed * 0x9E3779B97F4A7C15 + (step + 1) * 0xD1B54A32D192ED03) & _MASK64
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK64
    z ^= z >> 31
    return (z >> 32) % height, (z & 0xFFFFFFFF) % width


_NOISE_UNIT = 32.0  # the tile stores N(0, 1) * 32 as int8 (clipped at 4 sigma)


@functools.lru_cache(maxsize=4)
def _noise_tile(height: int, width: int) -> np.ndarray:
    g = np.random.default_rng(0x5EED).standard_normal((2 * height, 2 * width, 3))
    return np.clip(np.rint(g * _NOISE_UNIT), -127, 127).astype(np.int8)


# ---------------------------------------------------------------------- vehicles
# Box corners in the car's frame, as fractions of (length, width, height): bit 2 = front (+x),
# bit 1 = left (+y), bit 0 = top.
_BOX = [[(i >> 2) - 0.5, ((i >> 1) & 1) - 0.5, i & 1] for i in range(8)]


def _rect(axis: int, at: float, lo: tuple[float, float], hi: tuple[float, float]) -> list:
    """Corner cycle of a rectangle on the box face `axis` = at (fractions, as in _BOX)."""
    (a0, b0), (a1, b1) = lo, hi
    pts = [(a0, b0), (a0, b1), (a1, b1), (a1, b0)]
    return [[at, u, v] if axis == 0 else [u, at, v] for u, v in pts]


_GLASS_Z = (0.6, 0.9)  # window band, fraction of the height
_DETAILS = (
    _rect(0, -0.5, (-0.4, _GLASS_Z[0]), (0.4, _GLASS_Z[1]))  # rear window
    + _rect(0, 0.5, (-0.4, _GLASS_Z[0]), (0.4, _GLASS_Z[1]))  # windscreen
    + _rect(1, -0.5, (-0.38, _GLASS_Z[0]), (0.3, _GLASS_Z[1]))  # right side windows
    + _rect(1, 0.5, (-0.38, _GLASS_Z[0]), (0.3, _GLASS_Z[1]))  # left side windows
    + _rect(0, -0.5, (-0.46, 0.42), (-0.3, 0.52))  # rear lights
    + _rect(0, -0.5, (0.3, 0.42), (0.46, 0.52))
)
_CORNERS = np.array(_BOX + _DETAILS, dtype=float)
# Polygons as corner cycles: the box's rear (-x), right (-y), front (+x), left (+y) and roof
# faces (the bottom is never seen), then the details drawn over them.
_FACES = np.array(
    [[0, 1, 3, 2], [0, 4, 5, 1], [4, 6, 7, 5], [2, 3, 7, 6], [1, 5, 7, 3]]
    + [list(range(8 + 4 * k, 12 + 4 * k)) for k in range(len(_DETAILS) // 4)]
)
_PARENT = (0, 1, 2, 3, 4, 0, 2, 1, 3, 0, 0)  # box face each polygon lies on
_SHADE = np.array([0, 1, 0, 1, 2, 0, 0, 1, 1, 0, 0])  # Appearance.vehicle_shading entry used
_WINDOWS, _LIGHTS = range(5, 9), range(9, 11)  # detail polygons
_WINDOW_PX, _LIGHT_PX = 6.0, 12.0  # car width (px) from which windows, lights are drawn
# Box faces anti-aliased (their edges carry a far car's size), details aliased (cheaper).
_LINE = tuple(cv2.LINE_AA if k < 5 else cv2.LINE_8 for k in range(len(_FACES)))
_GLASS_BGR = (52.0, 44.0, 38.0)  # tinted glass
_LIGHT_BGR = (30.0, 30.0, 170.0)  # unlit rear lights


@functools.lru_cache(maxsize=16)
def _corner_basis(height_m: float) -> np.ndarray:
    """(7, corners, 4): a car's features q = (x, y, L cos yaw, L sin yaw, W cos yaw, W sin yaw,
    1) -> the world (X, Y, Z, 1) of each box and detail corner, linearly (q @ basis)."""
    fx, fy, fz = _CORNERS.T
    basis = np.zeros((7, len(_CORNERS), 4))
    basis[0, :, 0] = basis[1, :, 1] = basis[6, :, 3] = 1.0
    basis[2, :, 0] = basis[3, :, 1] = fx
    basis[4, :, 1], basis[5, :, 0] = fy, -fy
    basis[6, :, 2] = fz * height_m
    return basis


@functools.lru_cache(maxsize=128)
def _polygons(faces: int, windows: bool, lights: bool) -> tuple[int, ...]:
    """Polygons drawn for a car whose visible box faces are the bits of `faces` (bit k: box
    face k), details included where they are large enough."""
    return tuple(
        k for k, parent in enumerate(_PARENT)
        if faces >> parent & 1 and (k < 5 or (windows if k in _WINDOWS else lights))
    )  # fmt: skip


class _Paint(dict):
    """vehicle id -> (body colour, unhazed polygon colours as int BGR tuples), on first sight."""

    def __init__(self, app: Appearance) -> None:
        super().__init__()
        self.app = app
        shade = np.array(app.vehicle_shading)[_SHADE][:, None]
        self.k1 = np.where(np.arange(len(_FACES)) < 5, 1.0, 0.0)[:, None] * shade
        k0 = np.zeros((len(_FACES), 3))
        k0[5:9], k0[9:] = _GLASS_BGR, _LIGHT_BGR
        self.k0 = k0 * shade
        self.horizon = np.array(app.sky_horizon_bgr, float)

    def __missing__(self, vehicle_id: str):
        colour = self.k0 + self.k1 * np.array(self.app.vehicle_colour(vehicle_id), float)
        self[vehicle_id] = (colour, [tuple(c) for c in np.rint(colour).astype(int).tolist()])
        return self[vehicle_id]

    def fills(self, cars: list[tuple[str, float]]) -> list:
        """Polygon colours of each (vehicle id, distance) seen: faded towards the horizon
        colour beyond the haze start (one numpy pass over all the hazed cars)."""
        out = [self[vid][1] for vid, _ in cars]
        far = [k for k, (_, dist) in enumerate(cars) if dist > _HAZE_START_M]
        if self.app.haze > 0 and far:
            colour = np.stack([self[cars[k][0]][0] for k in far])  # (cars, polygons, 3)
            beyond = np.array([cars[k][1] for k in far]) - _HAZE_START_M
            alpha = (self.app.haze * -np.expm1(-beyond / self.app.haze_distance_m))[:, None, None]
            hazed = np.rint(colour + alpha * (self.horizon - colour)).astype(int).tolist()
            for k, fill in zip(far, hazed):
                out[k] = fill
        return out


@functools.lru_cache(maxsize=16)
def _paint(app: Appearance) -> _Paint:
    return _Paint(app)


def _draw_vehicles(
    img: np.ndarray, snapshot: Snapshot, model: CameraModel, camera: CameraConfig,
    app: Appearance,
) -> None:
    """Agents as shaded boxes (rear/front, side and roof faces), painted far to near.

    The usual frame shows one or two of the cars, so the cull and the choice of faces run in
    plain Python per car, and the numpy work (one projection of every corner of the cars in
    view) is a handful of calls whatever the number of cars."""
    host = snapshot.host
    height = app.vehicle_height_m
    # M: world (x, y, z, 1) -> camera frame, through the host frame (R (p_host - t)), in
    # plain Python: it is twelve numbers, and the cull below reads them one car at a time.
    c, s, tx, ty = world_to_host(host)
    rows = [(r0 * c - r1 * s, r0 * s + r1 * c, r2, r0 * tx + r1 * ty - rt)
            for (r0, r1, r2), rt in _extrinsics(model)]  # fmt: skip
    M = np.array(rows)
    # Rows of M for a car's centre at half its height (the bounding sphere's centre).
    (x0, x1, x2, x3), (y0, y1, y2, y3), (z0, z1, z2, z3) = rows
    x3, y3, z3 = x3 + x2 * height / 2, y3 + y2 * height / 2, z3 + z2 * height / 2
    cos_h, sin_h = _half_fov(camera)
    near, far = camera.near_m, camera.vehicle_range_m
    # The camera in the world, to pick the faces that look at it.
    mount_x, mount_y = float(model.t[0]), float(model.t[1])
    eye_x, eye_y = host.x_m + c * mount_x - s * mount_y, host.y_m + s * mount_x + c * mount_y
    roof = 16 if model.t[2] > height else 0
    focal = model.K[0, 0]
    paint = _paint(app)
    seen = []  # (distance, features, polygons, vehicle id)
    for v in snapshot.agents:
        # Cull on the bounding sphere: behind the near plane, beyond range, outside the frustum.
        z = z0 * v.x_m + z1 * v.y_m + z3
        r = 0.5 * math.sqrt(v.length_m * v.length_m + v.width_m * v.width_m + height * height)
        if z <= near - r or z >= far:
            continue
        xc = x0 * v.x_m + x1 * v.y_m + x3
        if abs(xc) * cos_h - z * sin_h >= r:
            continue
        cy, sy = math.cos(v.yaw_rad), math.sin(v.yaw_rad)
        dx, dy = eye_x - v.x_m, eye_y - v.y_m
        ahead, left = dx * cy + dy * sy, dy * cy - dx * sy  # the camera in the car's frame
        hl, hw = v.length_m / 2, v.width_m / 2
        faces = roof | (ahead < -hl) | (left < -hw) << 1 | (ahead > hl) << 2 | (left > hw) << 3
        yc = y0 * v.x_m + y1 * v.y_m + y3
        dist = math.sqrt(xc * xc + yc * yc + z * z)
        width_px = focal * v.width_m / max(dist, 1e-3)
        polys = _polygons(faces, width_px > _WINDOW_PX, width_px > _LIGHT_PX)
        q = (v.x_m, v.y_m, v.length_m * cy, v.length_m * sy, v.width_m * cy, v.width_m * sy, 1.0)
        seen.append((dist, q, polys, v.id))
    if not seen:
        return
    seen.sort(key=lambda item: -item[0])  # painter's algorithm: far cars first
    fills = paint.fills([(vid, dist) for dist, _, _, vid in seen])
    q = np.array([item[1] for item in seen])
    basis = _corner_basis(height)
    uvw = (q @ (basis @ (_fixed_point_K(model) @ M).T).reshape(7, -1)).reshape(len(q), -1, 3)
    if uvw[..., 2].min() >= near:  # (the third row of K is 0 0 1: w is depth)
        uv = cv2.convertPointsFromHomogeneous(uvw.reshape(-1, 1, 3).astype(np.float32))
        fixed = np.rint(uv[:, 0]).astype(np.int32).reshape(len(q), -1, 2)
        for corners, (_, _, polys, _), fill in zip(fixed, seen, fills):
            for k in polys:
                cv2.fillConvexPoly(img, corners[_FACES[k]], fill[k], _LINE[k], SHIFT)
        return
    # Some car reaches behind the near plane: clip its faces there.
    pc = (q @ (basis @ M.T).reshape(7, -1)).reshape(len(q), -1, 3)  # camera frame
    for corners, (_, _, polys, _), fill in zip(pc, seen, fills):
        for k in polys:
            poly = _clip_near(corners[_FACES[k]], model.K, near)
            if poly is not None:
                cv2.fillConvexPoly(img, poly, fill[k], _LINE[k], SHIFT)


@functools.lru_cache(maxsize=16)
def _extrinsics(model: CameraModel) -> tuple:
    """((R's row, (R t)'s entry) for each camera axis) as plain floats."""
    return tuple(zip(map(tuple, model.R.tolist()), (model.R @ model.t).tolist()))


@functools.lru_cache(maxsize=16)
def _fixed_point_K(model: CameraModel) -> np.ndarray:
    """K with its pixel rows scaled to SHIFT fractional bits (cv2's fixed point)."""
    return model.K * np.array([[1 << SHIFT], [1 << SHIFT], [1]])


@functools.lru_cache(maxsize=16)
def _half_fov(camera: CameraConfig) -> tuple[float, float]:
    """cos and sin of the half horizontal field of view, widened by 3 % for roll jitter."""
    half = math.atan((camera.width_px * 0.53 + 2) / camera.focal_px)
    return math.cos(half), math.sin(half)


def _clip_near(face: np.ndarray, K: np.ndarray, near_m: float) -> np.ndarray | None:
    """A camera-frame face (4, 3) clipped to Z >= near_m and projected (fixed-point pixels)."""
    inside = face[:, 2] >= near_m
    if not inside.any():
        return None
    out = []
    for i in range(len(face)):
        p, q = face[i], face[(i + 1) % len(face)]
        if inside[i]:
            out.append(p)
        if inside[i] != inside[(i + 1) % len(face)]:
            out.append(p + (near_m - p[2]) / (q[2] - p[2]) * (q - p))
    pts = np.array(out)
    uv = pts[:, :2] / pts[:, 2:3] * [K[0, 0], K[1, 1]] + K[:2, 2]
    return np.rint(uv * (1 << SHIFT)).astype(np.int32)


__all__ = ["SHIFT", "CameraConfig", "CameraModel", "DEFAULT_APPEARANCE", "camera_model", "render"]
