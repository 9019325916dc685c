"""Orchestrator: a ship and a manoeuvre → the engine → trajectories and figures, as result objects."""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from shipsim import engine
from shipsim import metrics as mt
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
    metrics : object or None
        Figures of the run (TurningMetrics, ZigZagMetrics, …; None when diverged or when the figures belong
        to the whole manoeuvre, as for a reverse spiral).
    diverged_time : float or None
        Time of divergence [s].
    diverged_state : dict or None
        Last state at divergence (named, edge units).
    """

    label: str
    status: str
    reason: str
    trajectory: Trajectory
    metrics: object | None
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
    summary: object | None = None  # figures of the whole manoeuvre (spirals)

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
                for key, val in run.metrics.to_dict().items():
                    if isinstance(val, (list, tuple)):  # lists (executes, overshoots, notes) as one cell
                        val = "; ".join(str(tuple(round(x, 6) for x in v)) if isinstance(v, (list, tuple))
                                        else (f"{v:.6g}" if isinstance(v, float) else str(v)) for v in val)
                    row[key] = val
            rows.append(row)
        return pd.DataFrame(rows)


def initial_states(ship: Ship, n: int) -> np.ndarray:
    """n copies of the straight-ahead state at the approach speed."""
    X0 = np.zeros((n, ship.n_state))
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

    def __getattr__(self, name):  # event_time, when the manoeuvre has events
        if name == "event_time" and hasattr(self.ctrl, "event_time"):
            return self.ctrl.event_time
        raise AttributeError(name)

    def on_event(self, te, Xe, idx):
        cmd = np.asarray(self.ctrl.on_event(te, Xe, idx), float).reshape(len(idx))
        return np.column_stack([cmd, Xe[:, IDELTA]])


def choose_dt(ship: Ship, manoeuvre, dt: float | None = None) -> float:
    """The step [s]: as given, else the manoeuvre's, else the ship's default rule shortened so that the
    rudder order falls exactly on a step."""
    if dt is not None:
        return dt
    if manoeuvre.dt_s is not None:
        return manoeuvre.dt_s
    dt = ship.default_dt()
    t_app = manoeuvre.approach.seconds(ship.L, ship.U0)
    return t_app / math.ceil(t_app / dt - 1e-9) if t_app > 0 else dt


def _integrate(ship: Ship, ctrl, n_runs: int, n_steps: int, dt: float, X0=None):
    X0 = initial_states(ship, n_runs) if X0 is None else X0

    def f(t, X, C, h, rows):
        return ship.derivatives(X, C[:, 0], h, C[:, 1], rows)

    return engine.integrate(f, X0, dt, n_steps, _WithRudderStart(ctrl), diverged=ship.runaway)


def integrate_manoeuvre(ship: Ship, manoeuvre, dt: float | None = None, X0: np.ndarray | None = None):
    """Run the engine for every run of ``manoeuvre`` at once; return (EngineResult, controller, dt)."""
    dt = choose_dt(ship, manoeuvre, dt)
    ctrl = manoeuvre.controller(ship.L, ship.U0, dt)
    res = _integrate(ship, ctrl, len(manoeuvre.labels()), manoeuvre.n_steps(ship.L, ship.U0, dt), dt, X0)
    return res, ctrl, dt


def trajectory_of(res: engine.EngineResult, i: int) -> Trajectory:
    """Trajectory of run i up to its last valid sample."""
    n = res.last[i] + 1
    S = res.states[:n, i]
    return Trajectory(t=res.t[:n], x=S[:, IX], y=S[:, IY], psi=S[:, IPSI], u=S[:, IU], v=S[:, IV],
                      r=S[:, IR], delta=S[:, IDELTA], delta_cmd=res.controls[:n, i, 0])


def _run_metrics(ship: Ship, manoeuvre, ctrl, traj: Trajectory, i: int):
    """The figures of run i, by manoeuvre type (None where they belong to the whole manoeuvre)."""
    kind = manoeuvre.type
    if kind == "turning_circle":
        m = mt.turning_metrics(traj, ctrl.n_order, ship.L, ship.U0, side=int(np.sign(ctrl.deltas[i])))
        GM, BG = ship.meta.get("GM_m"), ship.meta.get("BG_m")
        if GM and BG is not None and math.isfinite(m.steady_turning_diameter_m):
            from shipsim.analysis import steady_heel_deg

            U = m.steady_speed_ratio * ship.U0
            m = dataclasses.replace(m, steady_heel_deg=steady_heel_deg(U, m.steady_turning_diameter_m / 2, BG, GM))
        return m
    if kind == "initial_turning":
        return mt.initial_turning_metrics(traj, ctrl.n_order, ship.L, side=int(np.sign(ctrl.deltas[i])),
                                          heading_change_deg=manoeuvre.heading_change_deg)
    if kind == "zigzag":
        return mt.zigzag_metrics(traj, ctrl.n_order, manoeuvre.heading_deg[i], int(np.sign(ctrl.deltas[i])),
                                 ship.L, ship.U0)
    if kind == "pull_out":
        return mt.pull_out_metrics(traj, ctrl.n_midship, ship.L, ship.U0, side=int(np.sign(ctrl.deltas[i])))
    return None


def _summary(ship: Ship, manoeuvre, ctrl, runs):
    if manoeuvre.type == "spiral":
        return mt.spiral_metrics(list(ctrl.points), "direct", manoeuvre.steady.describe(),
                                 loop_tolerance_nd=10 * manoeuvre.steady.tolerance_nd)
    if manoeuvre.type == "reverse_spiral":
        win = manoeuvre.window.seconds(ship.L, ship.U0)
        pts = []
        for run in runs:
            if run.status != "ok":
                continue
            tr = run.trajectory
            sel = tr.t >= tr.t[-1] - win
            rr = tr.r[sel] * ship.L / tr.U[sel]
            pts.append({"delta_deg": float(np.degrees(np.mean(tr.delta[sel]))), "r_nd": float(np.mean(rr)),
                        "r_deg_s": float(np.degrees(np.mean(tr.r[sel]))), "U_m_s": float(np.mean(tr.U[sel])),
                        "steady": bool(np.ptp(rr) < 1e-3), "r_cmd_nd": float(run.label.split("=")[1])})
        return mt.spiral_metrics(pts, "reverse", f"P control K = {manoeuvre.gain:g} rad per unit r', mean over "
                                                 f"the last {manoeuvre.window}")
    return None


def _results(ship: Ship, manoeuvre, ctrl, res: engine.EngineResult, dt: float, first: int = 0) -> ManoeuvreResult:
    """Figures of the runs first … first + len(labels) of an engine result, as one manoeuvre's result."""
    out = ManoeuvreResult(ship=ship.name, manoeuvre=manoeuvre.name, type=manoeuvre.type, dt_s=dt)
    k_order = getattr(ctrl, "n_order", 0)
    for i, label in enumerate(manoeuvre.labels()):
        g = first + i
        traj = trajectory_of(res, g)
        if res.status[g] == engine.DIVERGED:
            k = res.last[g]
            out.runs.append(Run(label=label, status="diverged", reason=res.reason[g], trajectory=traj,
                                metrics=None, k_order=k_order, diverged_time=float(res.t[k]),
                                diverged_state=ship.state_dict(res.states[k, g])))
            continue
        out.runs.append(Run(label=label, status="ok", reason="", trajectory=traj,
                            metrics=_run_metrics(ship, manoeuvre, ctrl, traj, i), k_order=k_order))
    out.summary = _summary(ship, manoeuvre, ctrl, out.runs)
    return out


def run_many(ship: Ship, manoeuvres, dt: float | None = None) -> list:
    """Several manoeuvres on one ship integrated as ONE batch (one engine call); a result per manoeuvre.

    The step is that of the first manoeuvre (see :func:`choose_dt`); all must be able to share it.
    """
    from shipsim.manoeuvres.base import CompositeController

    dt = choose_dt(ship, manoeuvres[0], dt)
    ctrls = [m.controller(ship.L, ship.U0, dt) for m in manoeuvres]
    sizes = [len(m.labels()) for m in manoeuvres]
    comp = CompositeController(list(zip(ctrls, sizes)))
    res = _integrate(ship, comp, comp.n, max(m.n_steps(ship.L, ship.U0, dt) for m in manoeuvres), dt)
    out, first = [], 0
    for m, c, n in zip(manoeuvres, ctrls, sizes):
        out.append(_results(ship, m, c, res, dt, first))
        first += n
    return out


def run(ship: Ship, manoeuvre, dt: float | None = None) -> ManoeuvreResult:
    """Simulate a manoeuvre on a ship and measure its figures.

    Parameters
    ----------
    ship : Ship
        The ship.
    manoeuvre : TurningCircle, InitialTurning, ZigZag, DirectSpiral, ReverseSpiral or PullOut
        The manoeuvre spec; all its runs go through the engine as one batch.
    dt : float, optional
        Step [s]; default the manoeuvre's, else the ship's default rule.
    """
    res, ctrl, dt = integrate_manoeuvre(ship, manoeuvre, dt)
    return _results(ship, manoeuvre, ctrl, res, dt)
