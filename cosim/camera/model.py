"""The Host camera's configuration and its pinhole model: intrinsics, extrinsics, ground homography.

Frames as in cosim.render: host frame x forward, y left, z up on the ground under the car's
centre; camera frame (OpenCV) x right, y down, z along the optical axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from cosim.camera.ground import RasterConfig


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
    camera: CameraConfig,
    pitch_jitter_deg: float = 0.0,
    roll_jitter_deg: float = 0.0,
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
