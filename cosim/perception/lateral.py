"""toMiddle from the nearer road edge: a paper5_edges model's estimate where the road is wide.

A camera at the Host sees the nearer edge of the carriageway sharply and the farther one, on
three or four lanes, as a few pixels at the horizon: from the outer lane of a four-lane road
the image is nearly that of a three-lane road's outer lane, and a network asked for toMiddle
(to the middle of the whole carriageway) answers between the two. The distance to the nearer
edge is what the image shows; the map gives where that edge is (the same layout A1–A8 reads).

So a paper5_edges model estimates the distances to both outer edges besides toMiddle, and three
readings of toMiddle are blended:

    right_d + edge_r      from the right edge, weight exp(−edge_r / EDGE_SOFTMIN_M)
    left_d − edge_l       from the left edge,  weight exp(−edge_l / EDGE_SOFTMIN_M)
    the network's own     weight exp(−DIRECT_AS_EDGE_M / EDGE_SOFTMIN_M)

right_d / left_d are the edges' lateral offsets d (positive left) at the Host's position along
the road. The nearer edge decides; in the middle of a wide road both edges and the network's
own reading count. An edge that the map shows moving by more than STEADY_TOL_M near the Host
(a lane added or dropped without a taper, where the image shows the edge ahead and not the one
beside the car) gets no weight: there the others decide (`map_edges`).
"""

from __future__ import annotations

import math
import weakref
from typing import NamedTuple

import numpy as np

from cosim.road.road import Road

# m: a reading 1 m farther from its edge than the other counts e ≈ 2.7 times less; at the
# middle of a 4 m lane next to the edge (2 m against 10 m on four lanes) the far one counts 0.03 %.
EDGE_SOFTMIN_M = 1.0
# m: the network's own toMiddle counts as much as an edge read from this far. Its error grows
# with road width (it cannot count lanes on the far side), an edge reading's with distance;
# 8 m is the middle of four 4 m lanes, where both edges and it are alike.
DIRECT_AS_EDGE_M = 8.0
# An edge counts where the map shows it within STEADY_TOL_M of its place beside the Host from
# STEADY_BEHIND_M behind to STEADY_AHEAD_M ahead (the nearest ground the camera sees is ~5 m
# ahead of the car's centre; the edge it reads lies beyond that).
STEADY_BEHIND_M = 5.0
STEADY_AHEAD_M = 25.0
STEADY_TOL_M = 0.3
# m: the blend moves the network's own toMiddle by at most this much. The network's own error
# on a wide road is a shrinkage toward the middle (up to ~0.75 m on average in the outer lanes
# of four 4 m lanes), the safe side; an edge misread (the car yawed far off the road's
# direction, a ramp's edge) can be metres, toward the road's edge.
MAX_CORRECTION_M = 1.0


class MapEdges(NamedTuple):
    """The carriageway's outer edges at one place, as the map has them."""

    right_d: float  # m, d of the right edge (negative)
    left_d: float  # m, d of the left edge (positive)
    right_steady: bool  # the right edge stays put around here
    left_steady: bool


class _EdgeTable(NamedTuple):
    right: list[float]
    left: list[float]
    right_steady: list[bool]
    left_steady: list[bool]


_TABLES: weakref.WeakKeyDictionary[Road, _EdgeTable] = weakref.WeakKeyDictionary()


def _steady(edge: np.ndarray, road: Road) -> np.ndarray:
    """True where `edge` (one value per sample) moves less than STEADY_TOL_M within the window."""
    n = len(edge)
    behind = int(math.ceil(STEADY_BEHIND_M / road.ds_m))
    ahead = int(math.ceil(STEADY_AHEAD_M / road.ds_m))
    worst = np.zeros(n)
    rows = np.arange(n)
    for k in range(-behind, ahead + 1):
        # The sample k ahead: round a loop, held at the ends of an open road.
        ahead_k = (rows + k) % n if road.closed else np.clip(rows + k, 0, n - 1)
        worst = np.maximum(worst, np.abs(edge[ahead_k] - edge))
    return worst <= STEADY_TOL_M


def _table(road: Road) -> _EdgeTable:
    cached = _TABLES.get(road)
    if cached is not None:
        return cached
    # The Road's carriageway borders: the outer edges of the outermost lanes, as the labels'.
    right, left = road.right_border_m, road.left_border_m
    table = _EdgeTable(
        right.tolist(),
        left.tolist(),
        _steady(right, road).tolist(),
        _steady(left, road).tolist(),
    )
    _TABLES[road] = table
    return table


def map_edges(road: Road, s_m: float) -> MapEdges:
    """The carriageway's outer edges at s_m (m along the road) and whether each stays put."""
    t = _table(road)
    i = int(road.index(s_m))
    return MapEdges(t.right[i], t.left[i], t.right_steady[i], t.left_steady[i])


def to_middle_from_edges(
    edge_l: float,
    edge_r: float,
    direct: float,
    right_d: float,
    left_d: float,
    right_steady: bool = True,
    left_steady: bool = True,
) -> float:
    """toMiddle (m, positive left) from estimated distances to the left / right outer edges (m,
    positive inside), the network's own toMiddle (m) and the edges' offsets d from the map."""
    # Weights relative to the nearest reading (exp(0) = 1 for it): no overflow for any.
    near = min(edge_l if left_steady else math.inf, edge_r if right_steady else math.inf)
    near = min(near, DIRECT_AS_EDGE_M)
    w_l = math.exp((near - edge_l) / EDGE_SOFTMIN_M) if left_steady else 0.0
    w_r = math.exp((near - edge_r) / EDGE_SOFTMIN_M) if right_steady else 0.0
    w_d = math.exp((near - DIRECT_AS_EDGE_M) / EDGE_SOFTMIN_M)
    total = w_l * (left_d - edge_l) + w_r * (right_d + edge_r) + w_d * direct
    blend = total / (w_l + w_r + w_d)
    return min(max(blend, direct - MAX_CORRECTION_M), direct + MAX_CORRECTION_M)


def to_middle_from_edges_array(
    edge_l: np.ndarray,
    edge_r: np.ndarray,
    direct: np.ndarray,
    right_d: np.ndarray,
    left_d: np.ndarray,
) -> np.ndarray:
    """`to_middle_from_edges` over arrays of frames, both edges steady (static evaluation)."""
    edge_l, edge_r = np.asarray(edge_l, np.float64), np.asarray(edge_r, np.float64)
    near = np.minimum(np.minimum(edge_l, edge_r), DIRECT_AS_EDGE_M)
    w_l = np.exp((near - edge_l) / EDGE_SOFTMIN_M)
    w_r = np.exp((near - edge_r) / EDGE_SOFTMIN_M)
    w_d = np.exp((near - DIRECT_AS_EDGE_M) / EDGE_SOFTMIN_M)
    from_left = np.asarray(left_d, np.float64) - edge_l
    from_right = np.asarray(right_d, np.float64) + edge_r
    direct = np.asarray(direct, np.float64)
    total = w_l * from_left + w_r * from_right + w_d * direct
    blend = total / (w_l + w_r + w_d)
    return np.clip(blend, direct - MAX_CORRECTION_M, direct + MAX_CORRECTION_M)
