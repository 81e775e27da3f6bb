"""`output.video: true`: DIR/camera.mp4, one composite frame per perception update.

Each frame shows the camera image the perception saw (the CNN's own input when a CNN drives, the
default camera otherwise), the bird's-eye view and bars of estimated against true indicators
(a fourteen-indicator estimate shows its angle and dist_LL / dist_MM / dist_RR as D1-D3).
"""

from __future__ import annotations

from pathlib import Path

from cosim.camera.model import CameraConfig
from cosim.camera.video import VideoWriter, birdseye_view, composite_frame
from cosim.perception.seam import Perceived, RateLimited
from cosim.render import render
from cosim.road.road import Road
from cosim.sensing.affordance import GroundTruth
from cosim.sim.state import Snapshot


class Video:
    def __init__(self, path: Path, cfg, road: Road, perception: RateLimited) -> None:
        self.road = road
        self.perception = perception
        self.camera = CameraConfig()
        self.writer = VideoWriter(path.parent, fps=cfg.perception.rate_hz, filename=path.name)
        self._last: Perceived | None = None

    def add(self, snap: Snapshot, perceived: Perceived, truth: GroundTruth) -> None:
        if perceived is self._last:  # held estimate: no new perception frame
            return
        self._last = perceived
        image = getattr(self.perception.estimate, "last_image", None)
        if image is None:
            image = render(snap, self.road, self.camera)
        frame = composite_frame(
            image, birdseye_view(snap, self.road), _as_five(perceived), truth.five.as_dict()
        )
        self.writer.write(frame)

    def close(self) -> None:
        self.writer.close()


def _as_five(perceived: Perceived) -> dict[str, float]:
    if perceived.five is not None:
        return perceived.five.as_dict()
    f = perceived.fourteen
    return {"angle": f.angle, "d1": f.dist_ll, "d2": f.dist_mm, "d3": f.dist_rr}
