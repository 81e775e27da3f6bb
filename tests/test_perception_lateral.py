"""toMiddle from the nearer road edge (cosim.perception.lateral)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cosim.perception.lateral import to_middle_from_edges, to_middle_from_edges_array

FOUR_LANES = (-8.0, 8.0)  # right, left edge offsets of four 4 m lanes


def test_exact_edges_give_the_exact_offset_anywhere() -> None:
    for d in (-7.5, -6.0, -2.0, 0.0, 3.3, 6.0):
        edge_l, edge_r = FOUR_LANES[1] - d, d - FOUR_LANES[0]
        assert to_middle_from_edges(edge_l, edge_r, *FOUR_LANES) == pytest.approx(d)


def test_the_nearer_edge_decides() -> None:
    # Right lane (d = -6): the right edge read exactly, the far left edge 3 m short.
    tm = to_middle_from_edges(14.0 - 3.0, 2.0, *FOUR_LANES)
    assert tm == pytest.approx(-6.0, abs=0.01)
    # The same error on the near side moves toMiddle by the whole error.
    assert to_middle_from_edges(14.0, 2.0 + 0.5, *FOUR_LANES) == pytest.approx(-5.5, abs=0.01)


def test_in_the_middle_both_count_equally() -> None:
    # Both read 1 m long: the readings disagree by 2 m and the blend sits between them.
    assert to_middle_from_edges(9.0, 9.0, *FOUR_LANES) == pytest.approx(0.0)
    assert to_middle_from_edges(8.0, 8.0 + 1e-9, *FOUR_LANES) == pytest.approx(0.0, abs=1e-6)


def test_asymmetric_edges_and_no_overflow() -> None:
    # A lane addition on the left: the carriageway reaches 9.5 m left, 6 m right.
    assert to_middle_from_edges(9.0, 6.5, -6.0, 9.5) == pytest.approx(0.5, abs=0.01)
    assert math.isfinite(to_middle_from_edges(1e4, 1.0, -6.0, 6.0))


def test_array_form_matches_the_scalar_one() -> None:
    rng = np.random.default_rng(0)
    el, er = rng.uniform(-1, 16, 50), rng.uniform(-1, 16, 50)
    right, left = rng.uniform(-9, -3, 50), rng.uniform(3, 9, 50)
    got = to_middle_from_edges_array(el, er, right, left)
    want = [to_middle_from_edges(*v) for v in zip(el, er, right, left, strict=True)]
    assert got == pytest.approx(want)
