"""Orchestrator: a ship and a manoeuvre → the engine → trajectories and figures, as result objects."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from shipsim import engine
from shipsim.metrics import TurningMetrics, turning_metrics
from shipsim.model.ship import IDELTA, IPSI, IR, IU, IV, IX, IY, N_STATE, Ship
from shipsim.trajectory import Trajectory


@dataclass
class Run:
    """One run of a manoeuvre.

    Attributes
    ----------
    label : str
        e.g. '35 deg starboard'.
    status : str
        'ok' or 'diverged'.
    reason : str
        Why it diverged ('' when ok).
    trajectory : Trajectory
        Its time history (up to divergence, if any).
    metrics : TurningMetrics or None
        Figures (None when diverged).
    diverged_time : float or None
        Time of divergence [s].
    diverged_state : dict or None
        Last state at divergence (named, edge units).
    """

    label: str
    status: str
    reason: str
    trajectory: Trajectory
    metrics: TurningMetrics | None
    k_order: int
    diverged_time: float | None = None
    diverged_state: dict | None = None


@dataclass
class ManoeuvreResult:
    """All runs of one manoeuvre on one ship."""

    ship: str
    manoeuvre: str
    type: str
    dt_s: float
    runs: list = field(default_factory=list)

    @property
    def diverged(self) -> bool:
        return any(r.status == "diverged" for r in self.runs)

    def to_pandas(self):
        """Figures of every run, one row each, with ship, manoeuvre, step and status."""
        import pandas as pd

        rows = []
        for run in self.runs:
            row = {"ship": self.ship, "manoeuvre": self.manoeuvre, "run": run.label, "dt_s": self.dt_s,
                   "status": run.status, "reason": run.reason}
            if run.metrics is not None:
                d = run.metrics.to_dict()
                d["notes"] = "; ".join(d["notes"])
                row.update(d)
            rows.append(row)
        return pd.DataFrame(rows)


def initial_states(ship: Ship, n: int) -> np.ndarray:
    """n copies of the straight-ahead state at the approach speed."""
    X0 = np.zeros((n, N_STATE))
    X0[:, IU] = ship.U0
    return X0


class _WithRudderStart:
    """Adds the rudder angle at the start of each step to the manoeuvre's command (for the ideal gear)."""

    def __init__(self, ctrl):
        self.ctrl = ctrl

    def controls(self, t, X, idx):
        cmd = np.asarray(self.ctrl.controls(t, X, idx), float).reshape(len(idx))
        return np.column_stack([cmd, X[:, IDELTA]])

    def stop(self, t, X, idx):
        return self.ctrl.stop(t, X, idx)


def integrate_manoeuvre(ship: Ship, manoeuvre, dt: float | None = None, X0: np.ndarray | None = None):
    """Run the engine for every run of ``manoeuvre`` at once; return (EngineResult, controller, dt)."""
    if dt is None and manoeuvre.dt_s is None:
        # the default step, shortened so that the rudder order falls exactly on a step
        dt = ship.default_dt()
        t_app = manoeuvre.approach.seconds(ship.L, ship.U0)
        if t_app > 0:
            dt = t_app / math.ceil(t_app / dt - 1e-9)
    dt = dt or manoeuvre.dt_s
    ctrl = manoeuvre.controller(ship.L, ship.U0, dt)
    n = len(ctrl.deltas)
    X0 = initial_states(ship, n) if X0 is None else X0

    def f(t, X, C):
        return ship.derivatives(X, C[:, 0], dt, C[:, 1])

    res = engine.integrate(f, X0, dt, manoeuvre.n_steps(ship.L, ship.U0, dt), _WithRudderStart(ctrl),
                           diverged=ship.runaway)
    return res, ctrl, dt


def trajectory_of(res: engine.EngineResult, i: int) -> Trajectory:
    """Trajectory of run i up to its last valid sample."""
    n = res.last[i] + 1
    S = res.states[:n, i]
    return Trajectory(t=res.t[:n], x=S[:, IX], y=S[:, IY], psi=S[:, IPSI], u=S[:, IU], v=S[:, IV],
                      r=S[:, IR], delta=S[:, IDELTA], delta_cmd=res.controls[:n, i, 0])


def run(ship: Ship, manoeuvre, dt: float | None = None) -> ManoeuvreResult:
    """Simulate a manoeuvre on a ship and measure its figures.

    Parameters
    ----------
    ship : Ship
        The ship.
    manoeuvre : TurningCircle
        The manoeuvre spec.
    dt : float, optional
        Step [s]; default the manoeuvre's, else the ship's default rule.
    """
    res, ctrl, dt = integrate_manoeuvre(ship, manoeuvre, dt)
    out = ManoeuvreResult(ship=ship.name, manoeuvre=manoeuvre.name, type=manoeuvre.type, dt_s=dt)
    for i, label in enumerate(manoeuvre.labels()):
        traj = trajectory_of(res, i)
        if res.status[i] == engine.DIVERGED:
            k = res.last[i]
            out.runs.append(Run(label=label, status="diverged", reason=res.reason[i], trajectory=traj,
                                metrics=None, k_order=ctrl.n_order, diverged_time=float(res.t[k]),
                                diverged_state=ship.state_dict(res.states[k, i])))
            continue
        m = turning_metrics(traj, ctrl.n_order, ship.L, ship.U0, side=int(np.sign(ctrl.deltas[i])))
        out.runs.append(Run(label=label, status="ok", reason="", trajectory=traj, metrics=m,
                            k_order=ctrl.n_order))
    return out
