"""The perception seam: what an estimator returns, and the rate at which the loop asks for it.

An Estimator maps one step's Snapshot (and the step's ground truth, which the oracle returns
and a CNN does not look at) to a `Perceived`. `RateLimited` is what the run loop calls every
step: it asks its estimator for new indicators every 1/rate_hz seconds (15 Hz in the paper
against TORCS's 30 Hz images) and hands back the last estimate in between.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from cosim.sensing.affordance import DeepDrivingIndicators, GroundTruth, Indicators
from cosim.sim.state import Snapshot


@dataclass(frozen=True)
class Perceived:
    """One perception result and the time of the image it came from. A set the estimator does
    not estimate is None (a five-indicator CNN has no fourteen); the oracle gives both."""

    five: Indicators | None
    fourteen: DeepDrivingIndicators | None
    t_s: float


class Estimator(Protocol):
    def __call__(self, snap: Snapshot, truth: GroundTruth) -> Perceived: ...


class RateLimited:
    """The seam: a new estimate every 1/rate_hz s of simulated time, the last one in between.

    The only mutable object of the perception path; the run loop owns it for one run.
    """

    def __init__(self, estimate: Estimator, rate_hz: float) -> None:
        self.estimate = estimate
        self.period_s = 1.0 / rate_hz
        self._next_t_s = -1.0
        self._last: Perceived | None = None

    def observe(self, snap: Snapshot, truth: GroundTruth) -> Perceived:
        # A small tolerance: a period of a whole number of steps is not one in floats. Where
        # it is not a whole number of steps (1/15 s on 0.033 s steps), frames come on the
        # first step at or after their time: every second step, and a third now and then.
        t = snap.t_s
        if self._last is None or t >= self._next_t_s - 1e-6:
            first = self._last is None
            self._last = self.estimate(snap, truth)
            self._next_t_s = (t if first else self._next_t_s) + self.period_s
            if self._next_t_s <= t + 1e-6:  # fell behind (a step longer than the period)
                self._next_t_s = t + self.period_s
        return self._last
