"""Zig-zag δ/ψ (Kempf): rudder reversed each time the heading deviation from the original heading reaches ±ψ.

The original heading is the heading at the first execute. Executes are located inside the integration step
(cubic Hermite on ψ with ψ̇ = r) and the engine splits that step there, so a reversal never waits for the next
step; the reversal itself goes through the rate-limited steering gear.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shipsim.manoeuvres.base import Duration, steps_to_order
from shipsim.model.ship import IPSI, IR


def hermite_crossing(t0, t1, y0, y1, d0, d1, iters: int = 60):
    """Times in [t0, t1] where the cubic Hermite interpolants cross zero upwards (y0 < 0 ≤ y1), per element.

    Arrays y0, y1 (values), d0, d1 (derivatives) of equal shape; NaN where there is no such crossing.
    """
    y0, y1, d0, d1 = (np.asarray(a, float) for a in (y0, y1, d0, d1))
    h = t1 - t0
    cross = (y0 < 0) & (y1 >= 0)
    lo = np.zeros_like(y0)
    hi = np.ones_like(y0)
    for _ in range(iters):
        s = 0.5 * (lo + hi)
        val = ((1 + 2 * s) * (1 - s) ** 2 * y0 + s * (1 - s) ** 2 * h * d0 + s * s * (3 - 2 * s) * y1
               + s * s * (s - 1) * h * d1)
        below = val < 0
        lo = np.where(below, s, lo)
        hi = np.where(below, hi, s)
    return np.where(cross, t0 + 0.5 * (lo + hi) * h, np.nan)


@dataclass(frozen=True)
class ZigZag:
    """Zig-zag manoeuvre, one run per (rudder, heading) pair.

    Parameters
    ----------
    name : str
        Identifier.
    rudder_deg : tuple of float
        Rudder angle of the first execute, its sign the first side (positive = starboard) [deg].
    heading_deg : tuple of float
        Heading deviation ψ that triggers each reversal (positive) [deg].
    approach : Duration
        Straight run at zero rudder before the first execute.
    executes : int
        Number of executes (the first included); the run ends after the heading peak that follows the last.
    max_duration : Duration
        Time limit after the first execute.
    dt_s : float or None
        Step [s]; None = the ship's default.
    """

    name: str
    rudder_deg: tuple
    heading_deg: tuple
    approach: Duration
    executes: int
    max_duration: Duration
    dt_s: float | None = None
    type: str = "zigzag"
    environment: object = None

    def controller(self, L: float, U0: float, dt: float) -> "ZigZagController":
        n_order = int(round(self.approach.seconds(L, U0) / dt))
        return ZigZagController(np.radians(self.rudder_deg), np.radians(self.heading_deg), n_order, dt,
                                self.executes)

    def n_steps(self, L: float, U0: float, dt: float) -> int:
        return int(round(self.approach.seconds(L, U0) / dt)) + int(math.ceil(
            self.max_duration.seconds(L, U0) / dt))

    def labels(self) -> list[str]:
        return [f"{abs(d):g}/{p:g} first to {'starboard' if d > 0 else 'port'}"
                for d, p in zip(self.rudder_deg, self.heading_deg)]


class ZigZagController:
    """Executes and stop rule of a zig-zag (see :class:`ZigZag`)."""

    def __init__(self, deltas, triggers, n_order: int, dt: float, executes: int):
        self.amp = np.abs(np.asarray(deltas, float))
        self.deltas = np.asarray(deltas, float)  # first-execute commands (the sign is the first side)
        self.trigger = np.asarray(triggers, float)
        self.n_order = n_order
        self.dt = dt
        self.executes = executes
        n = len(self.amp)
        self.side = np.sign(self.deltas)
        self.count = np.zeros(n, dtype=int)
        self.psi0 = np.full(n, np.nan)
        self.psi_order = self.psi0  # same thing: the heading at the first execute
        self.execute_times = [[] for _ in range(n)]

    def controls(self, t, X, idx):
        k = int(round(t / self.dt))
        if k < self.n_order:
            return np.zeros(len(idx))
        if k == self.n_order:
            self.psi0[idx] = X[:, IPSI]
            self.count[idx] = 1
            for i in idx:
                self.execute_times[i].append(float(t))
        return self.side[idx] * self.amp[idx]

    def _live(self, idx):
        """Runs between their first and last execute (looking for the next)."""
        return (self.count[idx] >= 1) & (self.count[idx] < self.executes)

    def _past_trigger(self, psi, idx):
        """How far the heading psi [rad] (…, len(idx)) is past the current side's trigger [rad]."""
        return self.side[idx] * (psi - self.psi0[idx]) - self.trigger[idx]

    def event_time(self, t0, X0, t1, X1, idx):
        s = self.side[idx]
        te = hermite_crossing(t0, t1, self._past_trigger(X0[:, IPSI], idx), self._past_trigger(X1[:, IPSI], idx),
                              s * X0[:, IR], s * X1[:, IR])
        return np.where(self._live(idx), te, np.nan)

    def on_event(self, te, Xe, idx):
        self.side[idx] = -self.side[idx]
        self.count[idx] += 1
        for i, t in zip(idx, te):
            self.execute_times[i].append(float(t))
        return self.side[idx] * self.amp[idx]

    def stop(self, t, X, idx):
        return self.stop_many(np.array([t]), X[None], idx)[0]

    # several steps per engine call (see shipsim.engine): the command changes only at the first execute and at
    # events, so a chunk of steps is taken and cut before the first step in which any run has an event

    def steady_steps(self, t, idx) -> int:
        """Steps from the one starting at t [s] with the command controls() just returned: up to the first
        execute (which records the heading), then until an event (cut by :meth:`first_event`)."""
        return steps_to_order(int(round(t / self.dt)), self.n_order)

    def stop_many(self, ts, Xs, idx):
        """The stop rule for states Xs (K, len(idx), 7) at the times ts (K,) [s]: a (K, len(idx)) mask. After
        the last execute a run stops once its heading has peaked (the ship turns the new rudder's way)."""
        return (self.count[idx] >= self.executes) & (self.side[idx] * Xs[:, :, IR] > 0)

    def first_event(self, t0, X0, ts, Xs, idx) -> int:
        """How many leading steps of a chunk (states X0 at t0 [s], then Xs (K, len(idx), 7) at ts) hold no
        event of any run: the steps in which :meth:`event_time` would return NaN for every run."""
        y = self._past_trigger(np.concatenate([X0[None, :, IPSI], Xs[:, :, IPSI]]), idx)
        hit = ((y[:-1] < 0) & (y[1:] >= 0) & self._live(idx)).any(axis=1)
        return int(hit.argmax()) if hit.any() else len(ts)
