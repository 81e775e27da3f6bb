"""toMiddle from the nearer road edge: a paper5_edges model's estimate where the road is wide.

A camera at the Host sees the nearer edge of the carriageway sharply and the farther one, on
three or four lanes, as a few pixels at the horizon: from the outer lane of a four-lane road
the image is nearly that of a three-lane road's outer lane, and a network asked for toMiddle
(to the middle of the whole carriageway) answers between the two. The distance to the nearer
edge is what the image shows; the map gives where that edge is (the same layout A1–A8 reads).

So a paper5_edges model estimates the distances to both outer edges, and

    toMiddle = right_d + edge_r     (from the right edge)
    toMiddle = left_d − edge_l      (from the left edge)

are blended with weights exp(−edge / EDGE_SOFTMIN_M): the nearer edge's reading counts, both
count equally in the middle of the road (where their errors, alike on either side, cancel).
right_d / left_d are the edges' lateral offsets d (positive left) at the Host's position along
the road, from cosim.sensing.affordance.carriageway_edges.
"""

from __future__ import annotations

import math

import numpy as np

# m: a reading 1 m farther from its edge than the other counts e ≈ 2.7 times less; at the
# middle of a 4 m lane next to the edge (2 m against 10 m on four lanes) the far one counts 0.03 %.
EDGE_SOFTMIN_M = 1.0


def to_middle_from_edges(edge_l: float, edge_r: float, right_d: float, left_d: float) -> float:
    """toMiddle (m, positive left) from estimated distances to the left / right outer edges (m,
    positive inside) and those edges' offsets d from the carriageway's centreline (m)."""
    # Weights relative to the nearer reading: exp(0) = 1 for it, no overflow for either.
    nearer = min(edge_l, edge_r)
    w_l = math.exp((nearer - edge_l) / EDGE_SOFTMIN_M)
    w_r = math.exp((nearer - edge_r) / EDGE_SOFTMIN_M)
    return (w_l * (left_d - edge_l) + w_r * (right_d + edge_r)) / (w_l + w_r)


def to_middle_from_edges_array(
    edge_l: np.ndarray, edge_r: np.ndarray, right_d: np.ndarray, left_d: np.ndarray
) -> np.ndarray:
    """`to_middle_from_edges` over arrays of frames (static evaluation)."""
    edge_l, edge_r = np.asarray(edge_l, np.float64), np.asarray(edge_r, np.float64)
    nearer = np.minimum(edge_l, edge_r)
    w_l = np.exp((nearer - edge_l) / EDGE_SOFTMIN_M)
    w_r = np.exp((nearer - edge_r) / EDGE_SOFTMIN_M)
    from_left = np.asarray(left_d, np.float64) - edge_l
    from_right = np.asarray(right_d, np.float64) + edge_r
    return (w_l * from_left + w_r * from_right) / (w_l + w_r)
