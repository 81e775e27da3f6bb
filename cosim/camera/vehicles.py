"""The other cars in the Host's camera: shaded 3D boxes (body, windows, lights), far to near.

Each car is a box of its length and width and the appearance's vehicle height, centred on its
centre and turned by its yaw; the faces that look at the camera are projected by the camera's
pinhole model (cosim.camera.model) and filled in cv2's fixed point (cosim.camera.ground.SHIFT).
"""

from __future__ import annotations

import functools
import math

import cv2
import numpy as np

from cosim.camera.appearance import HAZE_START_M, Appearance
from cosim.camera.ground import SHIFT, world_to_host
from cosim.camera.model import CameraConfig, CameraModel
from cosim.sim.state import Snapshot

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
        fills = [tuple(c) for c in np.rint(colour).astype(int).tolist()]
        # its colours and their way to the horizon colour, as plain floats for fills
        rows = [list(zip(c, d)) for c, d in zip(colour.tolist(), (self.horizon - colour).tolist())]
        self[vehicle_id] = (rows, fills)
        return self[vehicle_id]

    def fills(self, cars: list[tuple[str, float, tuple[int, ...]]]) -> list:
        """Polygon colours of each (vehicle id, distance, polygons drawn) seen: faded towards
        the horizon colour beyond the haze start. The fade's share is one numpy pass over all
        the hazed cars (its expm1 as before); the mix of the drawn polygons' colours, a few
        dozen numbers, is plain Python (a numpy pass cost more in its calls), with the same
        operations: round(c + alpha (h - c))."""
        out = [self[vid][1] for vid, _, _ in cars]
        far = [k for k, (_, dist, _) in enumerate(cars) if dist > HAZE_START_M]
        if self.app.haze > 0 and far:
            beyond = np.array([cars[k][1] for k in far]) - HAZE_START_M
            alpha = (self.app.haze * -np.expm1(-beyond / self.app.haze_distance_m)).tolist()
            for k, a in zip(far, alpha):
                vid, _, polys = cars[k]
                rows, fill = self[vid][0], list(out[k])
                for j in polys:
                    fill[j] = [round(c + a * d) for c, d in rows[j]]
                out[k] = fill
        return out


@functools.lru_cache(maxsize=16)
def _paint(app: Appearance) -> _Paint:
    return _Paint(app)


# (camera, appearance, (paint, cos, sin of the half field of view)) of the last frame: frozen
# configurations, so identity spares the lru_caches' hashing of them (as cosim.render's).
_last: tuple = (None, None, None)


def _per_look(camera: CameraConfig, app: Appearance) -> tuple[_Paint, float, float]:
    global _last
    last = _last
    if last[0] is camera and last[1] is app:
        return last[2]
    found = (_paint(app), *_half_fov(camera))
    _last = (camera, app, found)
    return found


def draw_vehicles(
    img: np.ndarray,
    snapshot: Snapshot,
    model: CameraModel,
    camera: CameraConfig,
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
    paint, cos_h, sin_h = _per_look(camera, app)
    near, far = camera.near_m, camera.vehicle_range_m
    # The camera in the world, to pick the faces that look at it.
    mount_x, mount_y = float(model.t[0]), float(model.t[1])
    eye_x, eye_y = host.x_m + c * mount_x - s * mount_y, host.y_m + s * mount_x + c * mount_y
    roof = 16 if model.t[2] > height else 0
    focal = model.K[0, 0]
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
    fills = paint.fills([(vid, dist, polys) for dist, _, polys, vid in seen])
    q = np.array([item[1] for item in seen])
    basis = _corner_basis(height)
    uvw = (q @ (basis @ (_fixed_point_K(model) @ M).T).reshape(7, -1)).reshape(len(q), -1, 3)
    if uvw[..., 2].min() >= near:  # (the third row of K is 0 0 1: w is depth)
        uv = cv2.convertPointsFromHomogeneous(uvw.reshape(-1, 1, 3).astype(np.float32))
        fixed = np.rint(uv[:, 0]).astype(np.int32).reshape(len(q), -1, 2)
        faces = fixed.take(_FACES, axis=1)  # (cars, polygons, 4, 2): one gather for them all
        for corners, (_, _, polys, _), fill in zip(faces, seen, fills):
            for k in polys:
                cv2.fillConvexPoly(img, corners[k], fill[k], _LINE[k], SHIFT)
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
