"""toMiddle from the nearer road edge (cosim.perception.lateral)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from cosim.perception.lateral import (
    DIRECT_AS_EDGE_M,
    MAX_CORRECTION_M,
    STEADY_AHEAD_M,
    map_edges,
    to_middle_from_edges,
    to_middle_from_edges_array,
)
from cosim.road.build import road_from_centreline

FOUR_LANES = (-8.0, 8.0)  # right, left edge offsets of four 4 m lanes


def test_exact_readings_give_the_exact_offset_anywhere() -> None:
    for d in (-7.5, -6.0, -2.0, 0.0, 3.3, 6.0):
        edge_l, edge_r = FOUR_LANES[1] - d, d - FOUR_LANES[0]
        assert to_middle_from_edges(edge_l, edge_r, d, *FOUR_LANES) == pytest.approx(d)


def test_the_nearer_edge_decides() -> None:
    # Right lane (d = -6): the right edge read exactly, the far left edge 2 m short and the
    # network's own toMiddle 0.8 m short (the shrinkage toward the middle on wide roads).
    assert to_middle_from_edges(14.0 - 2.0, 2.0, -5.2, *FOUR_LANES) == pytest.approx(-6.0, abs=0.01)
    # An error of the near reading moves toMiddle by the whole error.
    tm = to_middle_from_edges(14.0, 2.0 + 0.5, -6.0, *FOUR_LANES)
    assert tm == pytest.approx(-5.5, abs=0.01)


def test_in_the_middle_of_a_wide_road_all_three_count_alike() -> None:
    # Both edges 8 m away and read so; the network reads 0.3 m: the mean of the three.
    assert to_middle_from_edges(8.0, 8.0, 0.3, *FOUR_LANES) == pytest.approx(0.1)
    assert DIRECT_AS_EDGE_M == 8.0


def test_an_edge_that_moves_near_the_host_gets_no_weight() -> None:
    # A lane added on the right just ahead: the right edge's reading is the new edge's.
    tm = to_middle_from_edges(8.4, 2.7, -2.9, -4.0, 5.6, right_steady=False)
    assert tm == pytest.approx(-2.85, abs=0.05)
    w_l, w_d = math.exp(-(8.4 - 8.0)), 1.0
    assert tm == pytest.approx((w_l * (5.6 - 8.4) + w_d * -2.9) / (w_l + w_d))
    # Neither edge steady: the network's own reading.
    assert to_middle_from_edges(3.0, 2.0, -1.2, -5, 5, False, False) == pytest.approx(-1.2)


def test_the_blend_moves_the_networks_own_reading_by_at_most_a_metre() -> None:
    assert MAX_CORRECTION_M == 1.0
    # The edges say -6, the network -3.5: no more than 1 m from the network's own reading.
    assert to_middle_from_edges(14.0, 2.0, -3.5, *FOUR_LANES) == pytest.approx(-4.5)
    got = to_middle_from_edges_array([14.0, 2.0], [2.0, 14.0], [-3.5, 5.8], [-8, -8], [8, 8])
    assert got == pytest.approx([-4.5, 6.0], abs=0.01)


def test_no_overflow_for_far_readings() -> None:
    assert math.isfinite(to_middle_from_edges(1e4, 1e4, 0.5, -6.0, 6.0))
    assert to_middle_from_edges(1e4, 1.0, -4.5, -6.0, 6.0) == pytest.approx(-5.0, abs=0.01)


def test_array_form_matches_the_scalar_one() -> None:
    rng = np.random.default_rng(0)
    el, er, tm = rng.uniform(-1, 16, 50), rng.uniform(-1, 16, 50), rng.uniform(-6, 6, 50)
    right, left = rng.uniform(-9, -3, 50), rng.uniform(3, 9, 50)
    got = to_middle_from_edges_array(el, er, tm, right, left)
    want = [to_middle_from_edges(*v) for v in zip(el, er, tm, right, left, strict=True)]
    assert got == pytest.approx(want)


def test_map_edges_mark_a_lane_addition_as_moving() -> None:
    # 3 lanes of 3.5 m for 300 m, then 4 (no taper): the edges step out by 1.75 m each.
    xy = np.stack([np.arange(0.0, 601.0), np.zeros(601)], axis=1)
    road = road_from_centreline(xy, lane_widths_m=(3.5,) * 4, closed=False)
    offsets, widths = road.lane_offsets_m.copy(), road.lane_widths_m.copy()
    count = road.lane_count.copy()
    offsets[:300] = (-3.5, 0.0, 3.5, np.nan)
    widths[:300, 3] = np.nan
    count[:300] = 3
    right, left = road.right_border_m.copy(), road.left_border_m.copy()
    right[:300], left[:300] = -5.25, 5.25
    road = dataclasses.replace(
        road,
        lane_offsets_m=offsets,
        lane_widths_m=widths,
        lane_count=count,
        right_border_m=right,
        left_border_m=left,
    )
    before = map_edges(road, 100.0)
    assert before.left_d - before.right_d == pytest.approx(10.5)
    assert before.right_steady and before.left_steady
    assert not map_edges(road, 300.0 - STEADY_AHEAD_M / 2).right_steady
    after = map_edges(road, 400.0)
    assert after.left_d - after.right_d == pytest.approx(14.0)
    assert after.right_steady and after.left_steady
