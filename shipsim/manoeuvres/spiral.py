"""Spiral manoeuvres: direct (Dieudonné) and reverse (Bech), and the pull-out.

Direct spiral: the rudder is stepped through a list of angles, each held until the yaw rate is steady, each
starting from the state the previous one left — so a course-unstable ship shows its hysteresis loop.
Steady means: held at least ``min_hold`` and the yaw rate changed by less than ``tolerance_nd`` (in r' = rL/U0)
over the last ``window``; a point not steady after ``max_hold`` is recorded as not steady.

Reverse spiral: each run holds a commanded yaw rate with a proportional rudder controller
δ_c = K·(r'_cmd − r'); the mean rudder angle and yaw rate over the last window make one point. The points are
independent runs and go through the engine as one batch. Feedback holds the unstable branch too.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shipsim.manoeuvres.base import Duration
from shipsim.model.ship import IDELTA, IR, IU, IV


@dataclass(frozen=True)
class SteadyRule:
    """When a held rudder angle counts as steady (times as Durations, tolerance in r' [-])."""

    window: Duration
    tolerance_nd: float
    min_hold: Duration
    max_hold: Duration

    def describe(self) -> str:
        return (f"held at least {self.min_hold}, steady when r' changed < {self.tolerance_nd:g} over the last "
                f"{self.window} (at most {self.max_hold})")


@dataclass(frozen=True)
class DirectSpiral:
    """Direct spiral: one run through the rudder sequence.

    Parameters
    ----------
    name : str
        Identifier.
    rudder_deg : tuple of float
        The rudder sequence, typically from one side to the other and back [deg].
    approach : Duration
        Straight run at zero rudder before the first angle.
    steady : SteadyRule
        Steadiness test.
    dt_s : float or None
        Step [s].
    """

    name: str
    rudder_deg: tuple
    approach: Duration
    steady: SteadyRule
    dt_s: float | None = None
    type: str = "spiral"
    environment: object = None

    def controller(self, L, U0, dt):
        return DirectSpiralController(np.radians(self.rudder_deg), int(round(self.approach.seconds(L, U0) / dt)),
                                      dt, L, U0, self.steady)

    def n_steps(self, L, U0, dt):
        hold = self.steady.max_hold.seconds(L, U0)
        return int(round(self.approach.seconds(L, U0) / dt)) + int(math.ceil(len(self.rudder_deg) * hold / dt)) + 1

    def labels(self):
        return ["direct spiral"]


class DirectSpiralController:
    """Steps the rudder through the sequence when the yaw rate is steady; records the points."""

    def __init__(self, deltas, n_order, dt, L, U0, rule: SteadyRule):
        self.seq = np.asarray(deltas, float)
        self.n_order, self.dt, self.L, self.U0 = n_order, dt, L, U0
        self.window = rule.window.seconds(L, U0)
        self.tol = rule.tolerance_nd
        self.min_hold = rule.min_hold.seconds(L, U0)
        self.max_hold = rule.max_hold.seconds(L, U0)
        self.j = 0
        self.t_start = None
        self.hist_t: list = []
        self.hist = []
        self.points: list = []  # dicts: delta_deg, r_nd, r_deg_s, U_m_s, steady, t_s
        self.psi_order = np.full(1, np.nan)

    def controls(self, t, X, idx):
        k = int(round(t / self.dt))
        if k < self.n_order:
            return np.zeros(len(idx))
        if self.t_start is None:
            self.t_start = t
        return np.full(len(idx), self.seq[min(self.j, len(self.seq) - 1)])

    def stop(self, t, X, idx):
        if self.t_start is None or len(idx) == 0:
            return np.zeros(len(idx), bool)
        r = float(X[0, IR])
        self.hist_t.append(t)
        self.hist.append((r, float(np.hypot(X[0, IU], X[0, IV])), float(X[0, IDELTA])))
        held = t - self.t_start
        if held < self.min_hold:
            return np.zeros(len(idx), bool)
        ht = np.asarray(self.hist_t)
        k0 = int(np.searchsorted(ht, t - self.window))
        r_old = self.hist[k0][0]
        change = abs(r - r_old) * self.L / self.U0
        steady = change < self.tol
        if steady or held >= self.max_hold:
            win = np.asarray([h[0] for h in self.hist[k0:]])
            Uw = np.asarray([h[1] for h in self.hist[k0:]])
            self.points.append({"delta_deg": math.degrees(self.seq[self.j]), "r_nd": float(np.mean(win * self.L / Uw)),
                                "r_deg_s": math.degrees(float(np.mean(win))), "U_m_s": float(np.mean(Uw)),
                                "steady": bool(steady), "t_s": float(t)})
            self.j += 1
            self.t_start = t
            self.hist_t, self.hist = [], []
        return np.full(len(idx), self.j >= len(self.seq))


@dataclass(frozen=True)
class ReverseSpiral:
    """Reverse spiral: one run per commanded yaw rate r' (batch).

    Parameters
    ----------
    name : str
        Identifier.
    yaw_rate_nd : tuple of float
        Commanded r' = rL/U0 values [-].
    gain : float
        Proportional gain K: δ_c = K·(r'_cmd − r') [rad per unit r'].
    hold : Duration
        Time each run holds its rate; the point is the mean over the last ``window``.
    window : Duration
        Averaging window at the end of the hold.
    dt_s : float or None
        Step [s].
    """

    name: str
    yaw_rate_nd: tuple
    gain: float
    hold: Duration
    window: Duration
    approach: Duration = Duration(0.0, "s")
    dt_s: float | None = None
    type: str = "reverse_spiral"
    environment: object = None

    def controller(self, L, U0, dt):
        return ReverseSpiralController(np.asarray(self.yaw_rate_nd, float), self.gain, dt, L, U0)

    def n_steps(self, L, U0, dt):
        return int(math.ceil(self.hold.seconds(L, U0) / dt))

    def labels(self):
        return [f"r' = {r:+.3f}" for r in self.yaw_rate_nd]


class ReverseSpiralController:
    def __init__(self, r_cmd, gain, dt, L, U0):
        self.r_cmd, self.gain, self.dt, self.L, self.U0 = r_cmd, gain, dt, L, U0
        self.n_order = 0
        self.psi_order = np.full(len(r_cmd), np.nan)

    def controls(self, t, X, idx):
        return self.gain * (self.r_cmd[idx] - X[:, IR] * self.L / self.U0)

    def stop(self, t, X, idx):
        return np.zeros(len(idx), bool)


@dataclass(frozen=True)
class PullOut:
    """Pull-out: a steady turn to each side, then rudder to midship.

    Parameters
    ----------
    name : str
        Identifier.
    rudder_deg : tuple of float
        Rudder of the steady turn, one run each (both signs for both sides) [deg].
    approach : Duration
        Straight run at zero rudder first.
    turn : Duration
        How long the turn is held before the rudder returns to midship.
    after : Duration
        How long the run goes on at midship.
    dt_s : float or None
        Step [s].
    """

    name: str
    rudder_deg: tuple
    approach: Duration
    turn: Duration
    after: Duration
    dt_s: float | None = None
    type: str = "pull_out"
    environment: object = None

    def controller(self, L, U0, dt):
        n0 = int(round(self.approach.seconds(L, U0) / dt))
        n1 = n0 + int(round(self.turn.seconds(L, U0) / dt))
        return PullOutController(np.radians(self.rudder_deg), n0, n1, dt)

    def n_steps(self, L, U0, dt):
        return (int(round(self.approach.seconds(L, U0) / dt)) + int(round(self.turn.seconds(L, U0) / dt))
                + int(math.ceil(self.after.seconds(L, U0) / dt)))

    def labels(self):
        return [f"{abs(d):g} deg {'starboard' if d > 0 else 'port'}" for d in self.rudder_deg]


class PullOutController:
    def __init__(self, deltas, n_order, n_midship, dt):
        self.deltas, self.n_order, self.n_midship, self.dt = np.asarray(deltas, float), n_order, n_midship, dt
        self.psi_order = np.full(len(deltas), np.nan)

    def controls(self, t, X, idx):
        k = int(round(t / self.dt))
        if k == self.n_order:
            self.psi_order[idx] = X[:, 2]
        return self.deltas[idx] if self.n_order <= k < self.n_midship else np.zeros(len(idx))

    def stop(self, t, X, idx):
        return np.zeros(len(idx), bool)
