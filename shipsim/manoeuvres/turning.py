"""Turning circle: a steady approach at zero rudder, then the rudder order, held until a heading change."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shipsim.manoeuvres.base import Duration, steps_to_order
from shipsim.model.ship import IPSI


@dataclass(frozen=True)
class TurningCircle:
    """Turning-circle manoeuvre (one run per rudder angle, integrated as one batch).

    Parameters
    ----------
    name : str
        Identifier (file stem).
    rudder_deg : tuple of float
        Rudder angles, positive = starboard turn [deg]; each is one run.
    approach : Duration
        Straight run at zero rudder before the order.
    stop_heading_change_deg : float
        Each run stops once its heading has changed this much from the heading at the order [deg].
    max_duration : Duration
        Time limit after the order.
    dt_s : float or None
        Integration step [s]; None = the ship's default.
    """

    name: str
    rudder_deg: tuple
    approach: Duration
    stop_heading_change_deg: float
    max_duration: Duration
    dt_s: float | None = None
    type: str = "turning_circle"
    environment: object = None

    def controller(self, L: float, U0: float, dt: float) -> "TurningController":
        """The controller for a ship of length L [m] and speed U0 [m/s] at step dt [s]."""
        n_order = int(round(self.approach.seconds(L, U0) / dt))
        return TurningController(np.radians(np.asarray(self.rudder_deg, float)), n_order, dt,
                                 math.radians(self.stop_heading_change_deg))

    def n_steps(self, L: float, U0: float, dt: float) -> int:
        """Maximum number of steps (approach plus time limit)."""
        return int(round(self.approach.seconds(L, U0) / dt)) + int(math.ceil(
            self.max_duration.seconds(L, U0) / dt))

    def labels(self) -> list[str]:
        return [f"{abs(d):g} deg {'starboard' if d > 0 else 'port' if d < 0 else 'midship'}"
                for d in self.rudder_deg]


class TurningController:
    """Zero rudder until step ``n_order``, then δ_i; stop at the heading change target.

    Parameters
    ----------
    deltas : ndarray (N,)
        Rudder commands after the order [rad].
    n_order : int
        Step index of the order (t_order = n_order·dt).
    dt : float
        Step [s].
    stop_change : float
        Heading change that ends a run [rad].
    """

    def __init__(self, deltas, n_order: int, dt: float, stop_change: float):
        self.deltas = np.asarray(deltas, float)
        self.n_order = n_order
        self.dt = dt
        self.stop_change = stop_change
        self.psi_order = np.full(self.deltas.shape, np.nan)
        self.sign = np.sign(self.deltas)

    def _step(self, t: float) -> int:
        return int(round(t / self.dt))

    def controls(self, t, X, idx):
        k = self._step(t)
        if k < self.n_order:
            return np.zeros(len(idx))
        if k == self.n_order:
            self.psi_order[idx] = X[:, IPSI]
        return self.deltas[idx]

    def stop(self, t, X, idx):
        return self.stop_many(np.array([t]), X[None], idx)[0]

    def steady_steps(self, t, idx) -> int:
        """Steps from the one starting at t [s] over which the command stays what controls() returned: up to the
        order (which records the heading), then for ever."""
        return steps_to_order(self._step(t), self.n_order)

    def stop_many(self, ts, Xs, idx):
        """The stop rule at each time of ts (K,) [s] for states Xs (K, len(idx), 7): a (K, len(idx)) mask. A run
        stops once its heading has changed by stop_change from the heading at the order."""
        after = np.rint(np.asarray(ts) / self.dt).astype(np.int64) > self.n_order
        change = self.sign[idx] * (Xs[:, :, IPSI] - self.psi_order[idx])
        return after[:, None] & (change >= self.stop_change)


@dataclass(frozen=True)
class InitialTurning:
    """Initial turning ability (MSC.137(76) 5.3.2): 10° rudder, run until the heading has changed 10°
    (a margin beyond, so the crossing is interpolated). One run per rudder angle.

    Parameters
    ----------
    name : str
        Identifier.
    rudder_deg : tuple of float
        Rudder angles, positive = starboard [deg] (the standard: ±10).
    heading_change_deg : float
        Heading change at which the figures are taken [deg] (the standard: 10).
    approach : Duration
        Straight run at zero rudder before the order.
    max_duration : Duration
        Time limit after the order.
    dt_s : float or None
        Step [s].
    """

    name: str
    rudder_deg: tuple
    heading_change_deg: float
    approach: Duration
    max_duration: Duration
    dt_s: float | None = None
    type: str = "initial_turning"
    environment: object = None

    def controller(self, L: float, U0: float, dt: float) -> TurningController:
        n_order = int(round(self.approach.seconds(L, U0) / dt))
        return TurningController(np.radians(np.asarray(self.rudder_deg, float)), n_order, dt,
                                 math.radians(self.heading_change_deg + 2.0))

    n_steps = TurningCircle.n_steps
    labels = TurningCircle.labels
