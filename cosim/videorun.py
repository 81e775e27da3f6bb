"""`output.video: true`: DIR/camera.mp4, one composite frame per perception update.

Each frame shows the camera image the perception saw (the CNN's own input when a CNN drives, the
default camera otherwise), the bird's-eye view and bars of estimated against true indicators.
"""

from __future__ import annotations

from pathlib import Path

from cosim.affordance import ground_truth
from cosim.render import CameraConfig, render
from cosim.video import VideoWriter, birdseye_view, composite_frame


class Video:
    def __init__(self, folder: Path, cfg, road, perception) -> None:
        self.road = road
        self.perception = perception
        self.camera = CameraConfig()
        self.writer = VideoWriter(folder, fps=cfg.perception.rate_hz)
        self._last = None

    def add(self, snap, perceived) -> None:
        if perceived is self._last:  # held estimate: no new perception frame
            return
        self._last = perceived
        image = getattr(self.perception.estimate, "last_image", None)
        if image is None:
            image = render(snap, self.road, self.camera)
        truth, _ = ground_truth(snap, self.road)
        frame = composite_frame(
            image, birdseye_view(snap, self.road), perceived.five.as_dict(), truth.as_dict()
        )
        self.writer.write(frame)

    def close(self) -> None:
        self.writer.close()
