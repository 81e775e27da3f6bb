from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from sweep_helpers import run_reference

from cosim.road.build import road_from_centreline, road_from_net
from cosim.road.road import Road


@pytest.fixture(scope="session")
def ellipse_road() -> Road:
    """A 3-lane loop of varying curvature (an ellipse, 300 x 150 m semi-axes)."""
    t = np.linspace(0, 2 * math.pi, 2000, endpoint=False)
    xy = np.stack([300 * np.cos(t), 150 * np.sin(t)], axis=1)
    return road_from_centreline(xy, lane_widths_m=(4.0, 4.0, 4.0), closed=True)


@pytest.fixture(scope="session")
def test_road() -> Road:
    from cosim.road.net import resolve_network

    return road_from_net(resolve_network("test"))


@pytest.fixture(scope="module")
def one_torch_thread():
    """One intra-op thread: on a shared 2-core machine torch's 2-thread barriers stall for
    seconds per op (measured 13.8 s vs 1.8 s for the GoogLeNet checks)."""
    import torch

    before = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(before)


@pytest.fixture(scope="session")
def reference(tmp_path_factory) -> Path:
    """The tiny 2 x 2 sweep with local workers, run once, uninterrupted (test_sweep*.py)."""
    return run_reference(tmp_path_factory.mktemp("reference"))
