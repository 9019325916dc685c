"""Manoeuvring figures as pure functions of trajectories (no ship, no engine).

Everything is measured at the midship point, from the rudder-order position, in the frame of the heading at
the order (see ``../shared/data/imo.md`` and docs/conventions.md). Crossing times and positions are found
by cubic Hermite interpolation between samples, using the rates (ψ̇ = r, ẋ, ẏ) the trajectory carries,
so the error is of fourth order in the step, like the integrator's — not the nearest sample.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from shipsim.trajectory import Trajectory

STEADY_WINDOW_DEG = 360.0
STEADY_TOLERANCE = 0.01


def hermite(t0, t1, y0, y1, d0, d1, tq):
    """Cubic Hermite interpolant through (t0, y0, y0') and (t1, y1, y1') evaluated at tq."""
    h = t1 - t0
    s = (tq - t0) / h
    h00 = (1 + 2 * s) * (1 - s) ** 2
    h10 = s * (1 - s) ** 2
    h01 = s * s * (3 - 2 * s)
    h11 = s * s * (s - 1)
    return h00 * y0 + h10 * h * d0 + h01 * y1 + h11 * h * d1


def crossing_time(t, y, ydot, level, start: int = 0):
    """First time ≥ t[start] at which y(t) rises through ``level``, Hermite-interpolated.

    Parameters
    ----------
    t, y, ydot : ndarray
        Samples of a function and its derivative.
    level : float
        Level to cross (in y's units).
    start : int
        Index to search from.

    Returns
    -------
    (time, k) : (float, int)
        Crossing time and the index k with t[k] ≤ time ≤ t[k+1]; (nan, -1) when never reached.
    """
    above = np.nonzero(y[start:] >= level)[0]
    if above.size == 0:
        return float("nan"), -1
    k1 = start + int(above[0])
    if k1 == start:
        return float(t[k1]), k1
    k = k1 - 1
    a, b = float(t[k]), float(t[k + 1])
    fa = float(y[k]) - level
    lo, hi = a, b
    # bisection on the cubic: robust, and 60 halvings reach round-off
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        fm = hermite(a, b, y[k], y[k + 1], ydot[k], ydot[k + 1], mid) - level
        if (fm >= 0) == (fa >= 0):
            lo, fa = mid, fm
        else:
            hi = mid
    return 0.5 * (lo + hi), k


def interpolate_at(traj: Trajectory, tq: float, k: int) -> dict:
    """Midship position, heading and speed at time tq within the step [t[k], t[k+1]] (Hermite)."""
    t = traj.t
    a, b = t[k], t[k + 1]
    xd, yd = traj.xdot, traj.ydot
    return {
        "x": float(hermite(a, b, traj.x[k], traj.x[k + 1], xd[k], xd[k + 1], tq)),
        "y": float(hermite(a, b, traj.y[k], traj.y[k + 1], yd[k], yd[k + 1], tq)),
        "psi": float(hermite(a, b, traj.psi[k], traj.psi[k + 1], traj.r[k], traj.r[k + 1], tq)),
        "U": float(np.interp(tq, [a, b], [traj.U[k], traj.U[k + 1]])),
    }


def refined_max(t, y, ydot, k: int) -> float:
    """Maximum of the Hermite interpolant near sample k, the largest sample of y [same units as y].

    Searches the two steps on either side of k by golden-section on the cubic (exact to the interpolant,
    so the error is of fourth order in the step, not the second order of the largest sample).
    """
    best = float(y[k])
    g = (math.sqrt(5) - 1) / 2
    for j in (k - 1, k):
        if j < 0 or j + 1 >= len(t):
            continue
        a, b = float(t[j]), float(t[j + 1])
        f = lambda tq: hermite(a, b, y[j], y[j + 1], ydot[j], ydot[j + 1], tq)
        lo, hi = a, b
        for _ in range(80):
            c, d = hi - g * (hi - lo), lo + g * (hi - lo)
            if f(c) > f(d):
                hi = d
            else:
                lo = c
        best = max(best, float(f(0.5 * (lo + hi))))
    return best


def fit_circle(x, y):
    """Least-squares circle through points (Kåsa fit): returns (xc, yc, R) [m]."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    xm, ym = x.mean(), y.mean()
    xs, ys = x - xm, y - ym
    A = np.column_stack([xs, ys, np.ones_like(xs)])
    rhs = xs * xs + ys * ys
    sol, *_ = np.linalg.lstsq(A, rhs, rcond=None)
    xc, yc = sol[0] / 2, sol[1] / 2
    R = math.sqrt(sol[2] + xc * xc + yc * yc)
    return xc + xm, yc + ym, R


def order_frame(traj: Trajectory, k_order: int):
    """Along-course and starboard-lateral coordinates of midship relative to the order position [m]."""
    x0, y0, psi0 = traj.x[k_order], traj.y[k_order], traj.psi[k_order]
    dx, dy = traj.x - x0, traj.y - y0
    c, s = math.cos(psi0), math.sin(psi0)
    return dx * c + dy * s, -dx * s + dy * c


@dataclass(frozen=True)
class TurningMetrics:
    """Turning-circle figures of one run (lengths in metres and in ship lengths; NaN = not reached).

    ``transfer_m`` and ``tactical_diameter_m`` are distances (positive whichever the side); ``side`` says
    which way the ship turned. ``notes`` lists what was not reached or not steady, and why.
    """

    side: str
    rudder_deg: float
    L_m: float
    t_order_s: float
    advance_m: float
    transfer_m: float
    tactical_diameter_m: float
    max_advance_m: float
    max_transfer_m: float
    time_to_90_s: float
    time_to_180_s: float
    time_to_360_s: float
    speed_at_90_m_s: float
    speed_at_180_m_s: float
    speed_at_270_m_s: float
    speed_at_360_m_s: float
    steady_turning_diameter_m: float
    steady_diameter_from_rate_m: float
    steady_speed_ratio: float
    steady_drift_deg: float
    steady_yaw_rate_deg_s: float
    steady_yaw_rate_nd: float
    steady_rule: str
    notes: tuple = field(default_factory=tuple)

    def to_dict(self) -> dict:
        """Flat dict; lengths also in ship lengths (keys ending in ``_L``)."""
        d = asdict(self)
        d["notes"] = list(self.notes)
        for key in ("advance", "transfer", "tactical_diameter", "max_advance", "max_transfer",
                    "steady_turning_diameter", "steady_diameter_from_rate"):
            d[f"{key}_L"] = d[f"{key}_m"] / self.L_m
        return d

    def to_pandas(self):
        """One-row DataFrame of :meth:`to_dict`."""
        import pandas as pd

        d = self.to_dict()
        d["notes"] = "; ".join(d["notes"])
        return pd.DataFrame([d])


def turning_metrics(traj: Trajectory, k_order: int, L: float, U0: float, side: int | None = None,
                    steady_window_deg: float = STEADY_WINDOW_DEG,
                    steady_tolerance: float = STEADY_TOLERANCE) -> TurningMetrics:
    """Turning-circle figures of a trajectory.

    Parameters
    ----------
    traj : Trajectory
        The run, sampled at least through the turn.
    k_order : int
        Sample index of the rudder order (the position and heading the figures are measured from).
    L : float
        Ship length [m].
    U0 : float
        Approach speed for the speed ratio [m/s].
    side : int, optional
        +1 starboard turn, −1 port; by default the sign of the rudder command after the order.
    steady_window_deg : float
        Heading change over which steadiness is judged: the last window of the run [deg].
    steady_tolerance : float
        Steady when (max − min)/|mean| of r and of U over that window are both below this [-].
    """
    if side is None:
        cmd = traj.delta_cmd[k_order:]
        side = int(np.sign(cmd[np.nonzero(cmd)[0][0]])) if np.any(cmd != 0) else 1
    sname = "starboard" if side > 0 else "port"
    t_order = float(traj.t[k_order])
    dpsi = side * (traj.psi - traj.psi[k_order])
    ddpsi = side * traj.r
    along, lat = order_frame(traj, k_order)
    notes = []

    def at(level_deg):
        tc, k = crossing_time(traj.t, dpsi, ddpsi, math.radians(level_deg), start=k_order)
        if k < 0:
            notes.append(f"heading change {level_deg:g} deg not reached")
            return float("nan"), None
        return tc, interpolate_at(traj, tc, k) if k + 1 < len(traj.t) else None

    def frame(p):
        if p is None:
            return float("nan"), float("nan")
        x0, y0, psi0 = traj.x[k_order], traj.y[k_order], traj.psi[k_order]
        dx, dy = p["x"] - x0, p["y"] - y0
        c, s = math.cos(psi0), math.sin(psi0)
        return dx * c + dy * s, side * (-dx * s + dy * c)

    t90, p90 = at(90.0)
    t180, p180 = at(180.0)
    t270, p270 = at(270.0)
    t360, p360 = at(360.0)
    adv, tr = frame(p90)
    _, td = frame(p180)
    k_end = len(traj.t) if math.isnan(t360) else int(np.searchsorted(traj.t, t360)) + 1
    c0, s0 = math.cos(traj.psi[k_order]), math.sin(traj.psi[k_order])
    xd, yd = traj.xdot, traj.ydot
    along_dot = xd * c0 + yd * s0
    lat_dot = side * (-xd * s0 + yd * c0)
    if k_end > k_order + 1:
        ka = k_order + int(np.argmax(along[k_order:k_end]))
        kt = k_order + int(np.argmax(side * lat[k_order:k_end]))
        max_adv = refined_max(traj.t, along, along_dot, ka)
        max_tr = refined_max(traj.t, side * lat, lat_dot, kt)
    else:
        max_adv = max_tr = float("nan")

    # steady phase: the last `steady_window_deg` of heading change in the run
    total = dpsi[-1]
    steady = dict(D=float("nan"), Dr=float("nan"), ratio=float("nan"), drift=float("nan"), r=float("nan"),
                  rnd=float("nan"))
    rule = (f"last {steady_window_deg:g} deg of heading change; steady when r and U vary < "
            f"{100 * steady_tolerance:g} % over it")
    if total >= steady_window_deg * math.pi / 180 + math.pi / 2:
        ks = int(np.nonzero(dpsi >= total - math.radians(steady_window_deg))[0][0])
        ks = max(ks, k_order)
        r_w, U_w = np.abs(traj.r[ks:]), traj.U[ks:]
        var_r = (r_w.max() - r_w.min()) / abs(r_w.mean())
        var_U = (U_w.max() - U_w.min()) / abs(U_w.mean())
        if var_r < steady_tolerance and var_U < steady_tolerance:
            _, _, R = fit_circle(traj.x[ks:], traj.y[ks:])
            Uf, rf = float(traj.U[-1]), float(abs(traj.r[-1]))
            steady = dict(D=2 * R, Dr=2 * Uf / rf, ratio=Uf / U0,
                          drift=math.degrees(float(traj.drift[-1])) * side,
                          r=math.degrees(rf), rnd=rf * L / Uf)
        else:
            notes.append(f"not steady: over the last {steady_window_deg:g} deg r varied "
                         f"{100 * var_r:.2g} % and U {100 * var_U:.2g} %")
    else:
        notes.append(f"run too short to judge a steady turn (needs {steady_window_deg + 90:g} deg of "
                     f"heading change, had {math.degrees(total):.0f})")

    return TurningMetrics(
        side=sname, rudder_deg=math.degrees(float(traj.delta_cmd[min(k_order, len(traj.t) - 1)])),
        L_m=L, t_order_s=t_order, advance_m=adv, transfer_m=tr, tactical_diameter_m=td,
        max_advance_m=max_adv, max_transfer_m=max_tr,
        time_to_90_s=t90 - t_order, time_to_180_s=t180 - t_order, time_to_360_s=t360 - t_order,
        speed_at_90_m_s=p90["U"] if p90 else float("nan"), speed_at_180_m_s=p180["U"] if p180 else float("nan"),
        speed_at_270_m_s=p270["U"] if p270 else float("nan"),
        speed_at_360_m_s=p360["U"] if p360 else float("nan"),
        steady_turning_diameter_m=steady["D"], steady_diameter_from_rate_m=steady["Dr"],
        steady_speed_ratio=steady["ratio"], steady_drift_deg=steady["drift"], steady_yaw_rate_deg_s=steady["r"],
        steady_yaw_rate_nd=steady["rnd"], steady_rule=rule, notes=tuple(notes))
